# expect: 4:47: initial cells at 12 um from the centre lie outside the wall of radius 10 um
surface: {kind: plane}
effects: {growth: {}, wall: {radius: 10 um}}
initial: {kind: ring, count: 5, length: 1 um, radius: 12 um}
stop: {cells: 10}
