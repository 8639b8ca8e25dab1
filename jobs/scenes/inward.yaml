# Inward growth: a ring of cells just inside a rigid circular wall of radius
# 30 um grows toward the centre until the disc is covered.
name: inward
seed: 1
surface:
  kind: plane
effects:
  growth: {rate: 3 um/h, spread: 0.5}
  division: {length: 6 um}
  contact: {stiffness: 4 MPa}
  noise: {form: per_step, amplitude: 1000 pN}
  wall:
    radius: 30 um
    stiffness: 4 MPa
integrator: {dt: 0.072 s}
initial:
  kind: ring
  count: 36
  radius: 28.5 um
  orientation: tangential
stop:
  coverage: 1.0
output:
  frame_every: 1 h
  series_every: 0.02 h
