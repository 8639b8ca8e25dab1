# expect: 4:31: integrator adaptive changes dt, and per_step noise depends on dt
surface: {kind: plane}
effects:
  noise: {amplitude: 1000 pN, form: per_step}
integrator: {method: adaptive}
initial: {kind: single}
stop: {cells: 10}
