# Convergence of each integrator on a deterministic scene (the accuracy study; see
# jobs/scenes/convergence.yaml): the final state at t = 0.3 h for a range
# of steps and tolerances, against Heun at 0.0009 s (the "reference" case).
# tools/accuracy-report fits the order of each method.
sweep: accuracy-convergence
scene: scenes/convergence.yaml
checkpoint: {every_seconds: 60}
cases:
  - set: {name: reference, integrator.method: heun, integrator.dt: 0.0009 s}
  - axes: {integrator.method: [euler, heun, implicit], integrator.dt: [0.144 s, 0.072 s, 0.036 s, 0.018 s, 0.009 s]}
  - set: {integrator.method: euler_stable}
    axes: {integrator.safety: [0.9, 0.5, 0.25, 0.125]}
  - set: {integrator.method: adaptive}
    axes: {integrator.tolerance: [1e-5 um, 1e-6 um, 1e-7 um, 1e-8 um]}
