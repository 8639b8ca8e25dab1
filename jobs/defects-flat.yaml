# Defect density against radius in a free flat colony (docs/reproduction.md,
# "The +1 defect at the south pole", its part on the free colony):
# jobs/scenes/flat.yaml (the paper's parameters on the plane, one cell at the
# origin) grown for 13.6 h (about 1,800 cells), the defects observable on,
# analysed every 4.5 h in rings of 2 um; tools/defects-study --density last
# reads the last analysed frame (t = 13.5 h).
sweep: defects-flat
scene: scenes/flat.yaml
checkpoint: {every_seconds: 60}
set:
  stop.cells: 100000
  stop.time: 13.6 h
  output.frame_every: 4.5 h
  output.analysis_frames: true
  analysis: {coverages: [], every: 4.5 h, bin_width: 2 um, observables: [order, density, defects]}
axes: {seed: {from: 1, to: 8}}
