# A free colony on the plane, grown from one cell to 2000 cells.
name: flat
seed: 1
surface:
  kind: plane
effects:
  growth: {rate: 3 um/h, spread: 0.5}
  division: {length: 6 um}
  contact: {stiffness: 4 MPa}
  noise: {form: per_step, amplitude: 1000 pN}
integrator: {dt: 0.072 s}
initial:
  kind: single
  position: [0 um, 0 um]
  angle: 0 deg
stop:
  cells: 2000
output:
  frame_every: 1 h
  series_every: 0.01 h
