# expect: 3:18: dt must be a time, not a list
surface: {kind: plane}
integrator: {dt: [1, 2]}
effects: {growth: {}}
initial: {kind: single}
stop: {cells: 10}
