# expect: 5:3: a circular wall cannot be combined with a channel
surface: {kind: plane}
effects:
  channel: {width: 30 um, outlet: 20 um}
  wall: {radius: 10 um}
initial: {kind: single}
stop: {cells: 10}
