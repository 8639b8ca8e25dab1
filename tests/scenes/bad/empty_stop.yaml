# expect: 5:1: stop needs at least one of coverage, cells, time, steps
surface: {kind: plane}
effects: {growth: {}}
initial: {kind: single}
stop: {}
