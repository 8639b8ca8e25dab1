# The small preset of tools/reproduce (--preset small): jobs/flat-unconfined.yaml with fewer
# seeds, for checking an installation in a few minutes.
sweep: small-flat-unconfined
scene: ../scenes/flat.yaml
checkpoint: {every_seconds: 60}
set:
  stop.cells: 2000
  output.frame_every: 4 h
  output.analysis_frames: true
  analysis: {every: 2 h, bin_width: 2 um, observables: [order, velocity, density, strain]}
axes: {seed: {from: 1, to: 1}}
