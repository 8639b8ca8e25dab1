# expect: 4:36: integrator.dt_min (120 s) must be below dt_max (60 s)
surface: {kind: plane}
effects: {contact: {}}
integrator: {method: euler_stable, dt_min: 2 min}
initial: {kind: single}
stop: {cells: 10}
