# The small preset of tools/reproduce (--preset small): jobs/sphere-paper.yaml with fewer
# seeds, for checking an installation in a few minutes.
sweep: small-sphere-paper
scene: ../scenes/sphere.yaml
checkpoint: {every_seconds: 60}
set:
  output.frame_every: 4 h
  output.analysis_frames: true
  analysis: {coverages: [0.2, 0.4, 0.6, 0.8, 1.0]}
cases:
  - set: {effects.division.length: 6 um}
    axes: {seed: {from: 1, to: 4}}
  - set: {effects.division.length: 3 um, integrator.dt: 0.036 s}  # as in jobs/sphere-paper.yaml
    axes: {seed: {from: 1, to: 2}}
