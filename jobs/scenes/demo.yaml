# A small spherical colony for checking an installation: the paper's
# parameters on a sphere of radius 9 um, grown from one cell at the north
# pole until the sphere is covered. Runs in a few seconds.
name: demo
seed: 1
surface: {kind: sphere, radius: 9 um}
cells: {diameter: 1 um, drag: 200 Pa*h}
effects:
  growth: {rate: 3 um/h, spread: 0.5}
  division: {length: 6 um}
  contact: {stiffness: 4 MPa}
  noise: {form: per_step, amplitude: 1000 pN}
integrator: {method: euler, dt: 0.072 s}
initial: {kind: single}
stop: {coverage: 1.0}
output: {frame_every: 0.5 h, series_every: 0.05 h}
analysis: {coverages: [0.2, 0.4, 0.6, 0.8, 1.0], observables: [order, velocity, density, pressure, strain]}
