# expect: 4:29: integrator.tolerance is not used by method euler
surface: {kind: plane}
effects: {contact: {}}
integrator: {method: euler, tolerance: 0.01 um}
initial: {kind: single}
stop: {cells: 10}
