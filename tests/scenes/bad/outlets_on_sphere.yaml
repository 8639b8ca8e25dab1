# expect: 5:3: a channel (with outlets) needs surface.kind: plane, not sphere
surface: {kind: sphere, radius: 14 um}
effects:
  growth: {}
  channel: {width: 30 um, outlet: 20 um}
initial: {kind: single}
stop: {coverage: 1.0}
