# The accuracy-cost study on a free flat colony (docs/accuracy.md):
# each integrator setting grown for 11 h (about 400 cells) on 12 seeds,
# white noise, analysed every 0.5 h; compared at the 11 h frame.
sweep: accuracy-flat
scene: scenes/flat.yaml
checkpoint: {every_seconds: 60}
set:
  effects.noise.form: white
  stop.time: 11 h
  analysis: {every: 0.5 h}
cases:
  - set: {name: reference, integrator.method: euler, integrator.dt: 0.072 s}
    axes: {seed: {from: 1, to: 8}}
  - set: {name: control, integrator.method: euler, integrator.dt: 0.072 s}
    axes: {seed: {from: 101, to: 108}}
  - set: {integrator.method: euler}
    axes: {integrator.dt: [0.144 s, 0.216 s], seed: {from: 1, to: 8}}
  - set: {integrator.method: heun}
    axes: {integrator.dt: [0.144 s], seed: {from: 1, to: 8}}
  - set: {integrator.method: euler_stable, integrator.dt: 0.072 s}
    axes: {integrator.safety: [0.5, 0.9], seed: {from: 1, to: 8}}
  - set: {integrator.method: adaptive, integrator.dt: 0.072 s}
    axes: {integrator.tolerance: [0.1 um], seed: {from: 1, to: 8}}
  - set: {integrator.method: implicit}
    axes: {integrator.dt: [0.36 s, 0.72 s], seed: {from: 1, to: 8}}
