# The deterministic scene of the accuracy study's convergence test
# (docs/accuracy.md): 30 growing cells packed in a disc, no noise and no
# division, so the motion is a smooth ODE whose final state at t = 0.3 h
# converges as the step shrinks.
name: convergence
seed: 3
surface: {kind: plane}
effects:
  growth: {rate: 3 um/h, spread: 0.5}
  contact: {stiffness: 4 MPa}
integrator: {method: euler, dt: 0.072 s}
initial: {kind: random, count: 30, radius: 7 um, length: 2.5 um}
stop: {time: 0.3 h}
output: {frame_every: 1 h, series_every: 0.01 h}
