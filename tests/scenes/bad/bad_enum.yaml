# expect: 2:17: kind: unknown value 'torus' (expected one of: plane|sphere)
surface: {kind: torus}
effects: {growth: {}}
initial: {kind: single}
stop: {cells: 10}
