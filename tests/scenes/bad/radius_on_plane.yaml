# expect: 2:24: surface.radius is only for a sphere
surface: {kind: plane, radius: 10 um}
effects: {growth: {}}
initial: {kind: single}
stop: {cells: 10}
