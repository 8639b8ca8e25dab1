# Fig. 1's unconfined colony, which the paper argues about but does not
# simulate (part of the reproduction): one cell on a plane grown to 2,000 cells, the paper's
# parameters; analysed every 2 h in rings of 2 um about the colony centre.
# Theory: v_r = k r / 2 and no preferred order (S ~ 0).
sweep: flat-unconfined
scene: scenes/flat.yaml
checkpoint: {every_seconds: 60}
set:
  stop.cells: 2000
  output.frame_every: 4 h
  output.analysis_frames: true
  analysis: {every: 2 h, bin_width: 2 um, observables: [order, velocity, density, strain]}
axes: {seed: {from: 1, to: 3}}
