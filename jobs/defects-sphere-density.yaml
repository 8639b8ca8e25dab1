# The defect density per slice at coverage 1 at l_d = 6 um, beside that of
# jobs/defects-sphere-3um.yaml (docs/reproduction.md, "The +1 defect at the
# south pole"): the paper's sphere (jobs/scenes/sphere.yaml) stopped at
# coverage 1.0 and analysed there only, with the defects observable. The
# analysis does not change the trajectory, so seed k's frame is the one
# jobs/defects-sphere.yaml analysed at coverage 1.0 for seed k.
sweep: defects-sphere-density
scene: scenes/sphere.yaml
checkpoint: {every_seconds: 60}
set:
  stop.coverage: 1.0
  output.frame_every: 4 h
  analysis:
    coverages: [1.0]
    observables: [order, density, defects]
  effects.division.length: 6 um
axes: {seed: {from: 1, to: 24}}
