# The reproduction's side-by-side run (tools/reproduce): jobs/flat-unconfined.yaml with the
# integrator setting that docs/accuracy.md recommends instead of the paper's
# explicit Euler at 0.072 s, and the dt-consistent (white) form of the noise,
# which matches the paper's per-step noise at 0.072 s.
sweep: fast-flat-unconfined
scene: ../scenes/flat.yaml
checkpoint: {every_seconds: 60}
set:
  effects.noise.form: white
  integrator.method: implicit
  integrator.dt: 0.72 s
  stop.cells: 2000
  output.frame_every: 4 h
  output.analysis_frames: true
  analysis: {every: 2 h, bin_width: 2 um, observables: [order, velocity, density, strain]}
axes: {seed: {from: 1, to: 3}}
