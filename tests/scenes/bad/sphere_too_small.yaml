# expect: 4:3: sphere radius 4 um is too small for cells of length 6 um
surface:
  kind: sphere
  radius: 4 um
effects: {growth: {}, division: {length: 6 um}}
initial: {kind: single}
stop: {coverage: 1.0}
