# expect: 5:8: stop.coverage needs a bounded surface
surface: {kind: plane}
effects: {growth: {}}
initial: {kind: single}
stop: {coverage: 0.5}
