# The accuracy-cost study on the paper's sphere (docs/accuracy.md):
# each integrator setting grown to coverage 1.0 on 12 seeds and analysed at
# coverages 0.2 ... 1.0, noise in its dt-consistent (white) form so that runs
# at different steps share one physics. The reference is the paper's scheme,
# explicit Euler at 0.072 s; "control" repeats it on 12 other seeds and so
# shows how far two ensembles of the same physics differ by chance.
# tools/accuracy-report turns the database into docs/accuracy.md.
sweep: accuracy
scene: scenes/sphere.yaml
checkpoint: {every_seconds: 60}
set:
  effects.noise.form: white
  stop.coverage: 1.0
  output.frame_every: 4 h
  analysis: {coverages: [0.2, 0.4, 0.6, 0.8, 1.0]}
cases:
  - set: {name: reference, integrator.method: euler, integrator.dt: 0.072 s}
    axes: {seed: {from: 1, to: 12}}
  - set: {name: control, integrator.method: euler, integrator.dt: 0.072 s}
    axes: {seed: {from: 101, to: 112}}
  - set: {integrator.method: euler}
    axes: {integrator.dt: [0.144 s, 0.18 s], seed: {from: 1, to: 12}}
  - set: {integrator.method: euler_stable, integrator.safety: 0.9}
    axes: {seed: {from: 1, to: 12}}
  - set: {integrator.method: adaptive, integrator.tolerance: 0.1 um}
    axes: {seed: {from: 1, to: 4}}
  - set: {integrator.method: implicit}
    axes: {integrator.dt: [0.144 s, 0.216 s, 0.36 s, 0.72 s, 1.44 s], seed: {from: 1, to: 12}}
