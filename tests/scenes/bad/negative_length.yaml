# expect: 3:42: length = -2 um is out of range (expected > 0 um)
surface: {kind: plane}
effects: {growth: {}, division: {length: -2 um}}
initial: {kind: single}
stop: {cells: 10}
