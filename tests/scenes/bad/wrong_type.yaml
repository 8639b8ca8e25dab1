# expect: 5:15: cells must be a whole number (got 'many')
surface: {kind: plane}
effects: {growth: {}}
initial: {kind: single}
stop: {cells: many}
