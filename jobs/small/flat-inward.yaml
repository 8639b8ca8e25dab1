# The small preset of tools/reproduce (--preset small): jobs/flat-inward.yaml with fewer
# seeds, for checking an installation in a few minutes.
sweep: small-flat-inward
scene: ../scenes/inward.yaml
checkpoint: {every_seconds: 60}
set:
  output.frame_every: 4 h
  output.analysis_frames: true
  analysis: {coverages: [0.2, 0.4, 0.6, 0.8, 1.0], slices: 20, observables: [order, velocity, density, strain]}
axes: {seed: {from: 1, to: 1}}
