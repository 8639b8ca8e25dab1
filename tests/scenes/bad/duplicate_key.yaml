# expect: 3:1: duplicate key 'surface'
surface: {kind: plane}
surface: {kind: sphere}
effects: {growth: {}}
initial: {kind: single}
stop: {cells: 10}
