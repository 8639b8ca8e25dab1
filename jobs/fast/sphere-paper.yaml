# The reproduction's side-by-side run (tools/reproduce): jobs/sphere-paper.yaml with the
# integrator setting that docs/accuracy.md recommends instead of the paper's
# explicit Euler at 0.072 s, and the dt-consistent (white) form of the noise,
# which matches the paper's per-step noise at 0.072 s.
sweep: fast-sphere-paper
scene: ../scenes/sphere.yaml
checkpoint: {every_seconds: 60}
set:
  effects.noise.form: white
  integrator.method: implicit
  integrator.dt: 0.72 s
  output.frame_every: 4 h
  output.analysis_frames: true
  analysis: {coverages: [0.2, 0.4, 0.6, 0.8, 1.0]}
cases:
  - set: {effects.division.length: 6 um}
    axes: {seed: {from: 1, to: 48}}
  - set: {effects.division.length: 3 um}
    axes: {seed: {from: 1, to: 12}}
