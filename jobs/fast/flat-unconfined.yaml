# The reproduction's side-by-side run (tools/reproduce): jobs/flat-unconfined.yaml
# with the setting docs/accuracy.md recommends for a free flat colony:
# explicit Euler at 1.5 x the paper's step (0.108 s; 3 x passed to 11 h, but
# at 1.83 of the stability limit 2, and at 2 x the contacts' fastest mode
# passes the limit before 2,000 cells in two seeds of three), with the
# dt-consistent (white) form of the noise, which matches the paper's per-step
# noise at 0.072 s. For the sphere the study found no faster setting that
# passes, and channel and inward growth were not studied: they run at the
# paper's step only.
sweep: fast-flat-unconfined
scene: ../scenes/flat.yaml
checkpoint: {every_seconds: 60}
set:
  effects.noise.form: white
  integrator.method: euler
  integrator.dt: 0.108 s
  stop.cells: 2000
  output.frame_every: 4 h
  output.analysis_frames: true
  analysis: {every: 2 h, bin_width: 2 um, observables: [order, velocity, density, strain]}
axes: {seed: {from: 1, to: 3}}
