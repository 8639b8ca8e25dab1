# The aster question (docs/reproduction.md, "The +1 defect at the south
# pole") at the shorter division length l_d = 3 um: otherwise as
# jobs/defects-sphere.yaml (jobs/scenes/sphere.yaml grown to coverage 1.3,
# the defects observable on, analysed at every tenth of coverage from 0.2 to
# 1.3, a particle frame at each), but at half the paper's step, as in
# jobs/sphere-paper.yaml: at dt = 0.072 s the guard stops these trials near
# t = 7 h (short cells' contacts relax in 0.03 s). tools/defects-study reads
# it beside the 6 um sweep.
sweep: defects-sphere-3um
scene: scenes/sphere.yaml
checkpoint: {every_seconds: 60}
set:
  output.frame_every: 4 h
  output.analysis_frames: true
  analysis:
    coverages: [0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0, 1.1, 1.2, 1.3]
    observables: [order, density, defects]
  effects.division.length: 3 um
  integrator.dt: 0.036 s
axes: {seed: {from: 1, to: 48}}
