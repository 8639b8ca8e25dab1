# Fig. 1's inward growth (part of the reproduction): a ring of 36 cells just inside a rigid
# circular wall of radius 30 um grows toward the centre until the ring
# closes (coverage 1); analysed at coverages 0.2 ... 1.0 in 20 rings.
# Theory: v_r = -k (R^2 - r^2) / 2r, radial order near the centre.
sweep: flat-inward
scene: scenes/inward.yaml
checkpoint: {every_seconds: 60}
set:
  output.frame_every: 4 h
  output.analysis_frames: true
  analysis: {coverages: [0.2, 0.4, 0.6, 0.8, 1.0], slices: 20, observables: [order, velocity, density, strain]}
axes: {seed: {from: 1, to: 3}}
