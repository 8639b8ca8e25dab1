# expect: 4:14: division length 1 um must exceed the cell diameter 1 um
surface: {kind: plane}
effects:
  division: {length: 1 um}
  growth: {}
initial: {kind: single}
stop: {cells: 10}
