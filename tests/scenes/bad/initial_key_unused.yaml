# expect: 4:25: initial.count is not used by initial kind 'single'
surface: {kind: plane}
effects: {growth: {}}
initial: {kind: single, count: 3}
stop: {cells: 10}
