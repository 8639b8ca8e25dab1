# expect: 5:8: stop.cells = 4 cannot be reached without effects.division (the colony keeps its 1 initial cell): add division, or a stop on time or steps
surface: {kind: plane}
effects: {growth: {}, contact: {}}
initial: {kind: single}
stop: {cells: 4}
