# expect: 5:8: stop.cells = 5 cannot be reached without effects.growth: the cells never grow to the division length 6 um, so the colony never holds more than 4 cells: add effects.growth, or a stop on time or steps
surface: {kind: plane}
effects: {division: {}, contact: {}}
initial: {kind: single, length: 20 um}
stop: {cells: 5}
