# The paper's spherical colony ("Strain rate controls alignment in growing
# bacterial monolayers", its table of parameters): one cell at the north pole
# of a sphere of radius 14 um, grown until coverage 1.3.
name: sphere
seed: 1
surface:
  kind: sphere
  radius: 14 um
cells:
  diameter: 1 um        # d0
  drag: 200 Pa*h        # zeta
effects:
  growth:
    rate: 3 um/h        # g0; each newborn draws g uniformly in [g0/2, 3g0/2]
    spread: 0.5
  division:
    length: 6 um        # l_d
  contact:
    stiffness: 4 MPa    # Y
  noise:
    form: per_step      # the paper's form; 'white' is dt-consistent
    amplitude: 1000 pN  # eta0, not given in the paper (a documented default)
integrator:
  method: euler
  dt: 0.072 s
neighbours:
  skin: 0.5 um
initial:
  kind: single          # at the north pole
  angle: 0 deg
stop:
  coverage: 1.3
output:
  frame_every: 0.5 h
  series_every: 0.01 h
