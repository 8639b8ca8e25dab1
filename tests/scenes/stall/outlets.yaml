# Passes decoding but never reaches its stop: outlets 3 um from the centre
# remove cells as fast as they are made, so a colony of 1 or 2 cells never
# holds 10. The no-progress guard (guards.no_progress, default 10 lifetimes
# of the slowest newborn: 10 x 0.233 h) stops it near t = 2.4 h.
name: stall-outlets
surface: {kind: plane}
effects:
  growth: {rate: 30 um/h}
  division: {}
  contact: {}
  channel: {width: 15 um, outlet: 3 um}
initial: {kind: single}
stop: {cells: 10}
