# A flat channel, periodic in y (width 30 um), with outlets at x = +-40 um
# that remove cells: the colony fills it and reaches a steady state.
name: channel
seed: 1
surface:
  kind: plane
effects:
  growth: {rate: 3 um/h, spread: 0.5}
  division: {length: 6 um}
  contact: {stiffness: 4 MPa}
  noise: {form: per_step, amplitude: 1000 pN}
  channel:
    width: 30 um        # period L_y
    outlet: 40 um       # x_o
integrator: {dt: 0.072 s}
initial:
  kind: random
  count: 20
  radius: 12 um
stop:
  time: 16 h
output:
  frame_every: 1 h
  series_every: 0.02 h
