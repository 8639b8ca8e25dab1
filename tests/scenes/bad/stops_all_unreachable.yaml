# expect: 5:8: stop.coverage cannot be reached without effects.growth (the cells' area never grows, and the initial cells cover 0.00133): add effects.growth, or a stop on time or steps; and stop.cells = 2 cannot be reached without effects.growth
surface: {kind: sphere, radius: 14 um}
effects: {division: {}, contact: {}}
initial: {kind: single}
stop: {coverage: 0.5, cells: 2}
