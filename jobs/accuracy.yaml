# The accuracy-cost study on the paper's sphere (issue 5; docs/accuracy.md):
# each integrator setting grown to coverage 1.0 on 12 seeds, noise in its
# dt-consistent (white) form so that runs at different steps share one
# physics. The reference is the paper's scheme, explicit Euler at 0.072 s;
# "control" repeats it on 12 other seeds and so shows how far two ensembles
# of the same physics differ by chance. tools/accuracy-report turns the
# database into docs/accuracy.md.
sweep: accuracy
scene: scenes/sphere.yaml
checkpoint: {every_seconds: 60}
set:
  effects.noise.form: white
  stop.coverage: 1.0
  output.frame_every: 2 h
cases:
  - set: {name: reference, integrator.method: euler, integrator.dt: 0.072 s}
    axes: {seed: {from: 1, to: 12}}
  - set: {name: control, integrator.method: euler, integrator.dt: 0.072 s}
    axes: {seed: {from: 101, to: 112}}
  - set: {integrator.method: euler}
    axes: {integrator.dt: [0.144 s, 0.18 s, 0.216 s], seed: {from: 1, to: 12}}
  - set: {integrator.method: heun}
    axes: {integrator.dt: [0.144 s], seed: {from: 1, to: 12}}
  - set: {integrator.method: euler_stable, integrator.dt: 0.072 s}
    axes: {integrator.safety: [0.5, 0.9], seed: {from: 1, to: 12}}
  - set: {integrator.method: adaptive, integrator.dt: 0.072 s}
    axes: {integrator.tolerance: [0.1 um], seed: {from: 1, to: 12}}
