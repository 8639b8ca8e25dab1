# expect: 5:8: stop.cells = 2 cannot be reached with effects.growth.rate 0 um/h: the cells never grow to the division length 6 um, so the colony never holds more than 1 cell: give effects.growth a rate above 0, or a stop on time or steps
surface: {kind: plane}
effects: {growth: {rate: 0 um/h}, division: {}, contact: {}}
initial: {kind: single}
stop: {cells: 2}
