# Passes decoding but never reaches its stop: the outlets at 1.6 um remove
# both daughters of the first division (born at x = +-1.75 um), and a
# colony with no cells left can never make progress: stopped at once.
name: stall-emptied
surface: {kind: plane}
effects:
  growth: {rate: 30 um/h, spread: 0}
  division: {}
  contact: {}
  channel: {width: 15 um, outlet: 1.6 um}
initial: {kind: single}
stop: {cells: 3}
