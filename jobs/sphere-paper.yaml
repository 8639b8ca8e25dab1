# The paper's spherical colonies (the reproduction, docs/reproduction.md): one cell at
# the north pole of a sphere of radius 14 um, grown until coverage 1.3, every
# parameter from the paper's table (jobs/scenes/sphere.yaml: d0 = 1 um,
# g0 = 3 um/h, Y = 4 MPa, zeta = 200 Pa h, dt = 0.072 s, the paper's
# per-step noise); 48 seeds at l_d = 6 um and 12 at l_d = 3 um, analysed at
# coverages 0.2 ... 1.0, with particle frames at those coverages for the
# pictures. tools/reproduce runs it; tools/figures draws it.
sweep: sphere-paper
scene: scenes/sphere.yaml
checkpoint: {every_seconds: 60}
set:
  output.frame_every: 4 h
  output.analysis_frames: true
  analysis: {coverages: [0.2, 0.4, 0.6, 0.8, 1.0]}
cases:
  - set: {effects.division.length: 6 um}
    axes: {seed: {from: 1, to: 48}}
  # the paper's dt = 0.072 s is unstable for l_d = 3 um: its shorter cells
  # turn faster, and all 12 trials were stopped by the guard near t = 7 h
  # (a contact relaxing in 0.03 s, dt x lambda = 2.1-2.4); half the step
  # keeps dt x lambda below 1.7 (measured; docs/reproduction.md)
  - set: {effects.division.length: 3 um, integrator.dt: 0.036 s}
    axes: {seed: {from: 1, to: 12}}
