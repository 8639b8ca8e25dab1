# expect: 4:7: dt: '0.072 um' is not a time
surface: {kind: plane}
integrator:
  dt: 0.072 um
effects: {growth: {}}
initial: {kind: single}
stop: {cells: 10}
