# The aster question (docs/reproduction.md, "The +1 defect at the south
# pole"): the paper's sphere at l_d = 6 um (jobs/scenes/sphere.yaml, as in
# jobs/sphere-paper.yaml), 48 seeds, grown to coverage 1.3 with the defects
# observable on and analysed at every tenth of coverage from 0.2 to 1.3, a
# particle frame at each for the pictures. tools/defects-study reads it.
sweep: defects-sphere
scene: scenes/sphere.yaml
checkpoint: {every_seconds: 60}
set:
  output.frame_every: 4 h
  output.analysis_frames: true
  analysis:
    coverages: [0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0, 1.1, 1.2, 1.3]
    observables: [order, density, defects]
  effects.division.length: 6 um
axes: {seed: {from: 1, to: 48}}
