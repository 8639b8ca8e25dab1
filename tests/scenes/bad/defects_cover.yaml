# expect: 10:20: cover = 1.5 is out of range (expected (0, 1])
surface: {kind: sphere, radius: 9 um}
effects:
  growth: {rate: 3 um/h}
  division: {length: 6 um}
  contact: {stiffness: 4 MPa}
initial: {kind: single}
stop: {coverage: 1.0}
analysis:
  defects: {cover: 1.5}
  observables: [order, defects]
