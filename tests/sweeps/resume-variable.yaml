# The variable-step and implicit integrators through a stop and a resume:
# their step size, random-draw key and guard figures are in the checkpoint.
sweep: resume-variable
scene: ../../jobs/scenes/demo.yaml
checkpoint: {every_steps: 2000, every_seconds: 30}
set: {effects.noise.form: white, stop.coverage: 0.6}
cases:
  - set: {integrator.method: adaptive, integrator.tolerance: 0.01 um}
  - set: {integrator.method: euler_stable}
  - set: {integrator.method: implicit, integrator.dt: 0.36 s}
