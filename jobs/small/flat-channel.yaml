# The small preset of tools/reproduce (--preset small): jobs/flat-channel.yaml with fewer
# seeds, for checking an installation in a few minutes.
sweep: small-flat-channel
scene: ../scenes/channel.yaml
checkpoint: {every_seconds: 60}
set:
  stop.time: 10 h
  output.frame_every: 4 h
  output.analysis_frames: true
  analysis: {every: 1 h, coverages: [], slices: 20, observables: [order, velocity, density, strain]}
axes: {seed: {from: 1, to: 1}}
