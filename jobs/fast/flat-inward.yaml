# The reproduction's side-by-side run (tools/reproduce): jobs/flat-inward.yaml with the
# integrator setting that docs/accuracy.md recommends instead of the paper's
# explicit Euler at 0.072 s, and the dt-consistent (white) form of the noise,
# which matches the paper's per-step noise at 0.072 s.
sweep: fast-flat-inward
scene: ../scenes/inward.yaml
checkpoint: {every_seconds: 60}
set:
  effects.noise.form: white
  integrator.method: implicit
  integrator.dt: 0.72 s
  output.frame_every: 4 h
  output.analysis_frames: true
  analysis: {coverages: [0.2, 0.4, 0.6, 0.8, 1.0], slices: 20, observables: [order, velocity, density, strain]}
axes: {seed: {from: 1, to: 3}}
