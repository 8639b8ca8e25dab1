# The paper's spherical study (l_d = 6 um, jobs/sphere-paper.yaml) asked for an
# error bar instead of 48 seeds: S at coverage 1 in every slice of the upper
# half to a standard error of 0.02, from a pilot of 8 seeds, at most 192. Its
# jobs are the paper's own (the same scenes, so the same keys): submitted into
# the database that ran sphere-paper, the seeds run already are not run again.
# docs/sweeps.md (precision targets) says how the seeds are chosen.
sweep: sphere-precision-0.02
scene: scenes/sphere.yaml
checkpoint: {every_seconds: 60}
set:
  output.frame_every: 4 h
  output.analysis_frames: true
  analysis: {coverages: [0.2, 0.4, 0.6, 0.8, 1.0]}
  effects.division.length: 6 um
precision:
  observable: S
  frame: {coverage: 1.0}
  slices: upper-half
  standard_error: 0.02
  seeds: {pilot: 8, max: 192}
