# Fig. 1's channel (part of the reproduction): periodic in y (L_y = 30 um), outlets at
# x = +-40 um, seeded with 20 cells; by ~8 h the channel is full and cells
# leave through the outlets at the rate they are made: a steady state,
# analysed every hour in 20 bins in x. Theory: v_x = k x, S_x -> 1.
sweep: flat-channel
scene: scenes/channel.yaml
checkpoint: {every_seconds: 60}
set:
  stop.time: 12 h
  output.frame_every: 4 h
  output.analysis_frames: true
  analysis: {every: 1 h, coverages: [], slices: 20, observables: [order, velocity, density, strain]}
axes: {seed: {from: 1, to: 2}}
