# expect: 3:44: stiffness: '1e300 GPa' is too large
surface: {kind: plane}
effects: {growth: {}, contact: {stiffness: 1e300 GPa}}
initial: {kind: single}
stop: {cells: 10}
