# expect: 2:7: name '../../x' must be one path component
name: ../../x
surface: {kind: plane}
effects: {growth: {}}
initial: {kind: single}
stop: {cells: 10}
