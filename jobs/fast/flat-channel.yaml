# The reproduction's side-by-side run (tools/reproduce): jobs/flat-channel.yaml with the
# integrator setting that docs/accuracy.md recommends instead of the paper's
# explicit Euler at 0.072 s, and the dt-consistent (white) form of the noise,
# which matches the paper's per-step noise at 0.072 s.
sweep: fast-flat-channel
scene: ../scenes/channel.yaml
checkpoint: {every_seconds: 60}
set:
  effects.noise.form: white
  integrator.method: implicit
  integrator.dt: 0.72 s
  stop.time: 12 h
  output.frame_every: 4 h
  output.analysis_frames: true
  analysis: {every: 1 h, coverages: [], slices: 20, observables: [order, velocity, density, strain]}
axes: {seed: {from: 1, to: 2}}
