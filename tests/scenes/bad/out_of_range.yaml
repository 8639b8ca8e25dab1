# expect: 3:28: spread = 1.5 is out of range (expected [0, 1))
surface: {kind: plane}
effects: {growth: {spread: 1.5}}
initial: {kind: single}
stop: {cells: 10}
