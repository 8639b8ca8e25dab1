# expect: 10:3: analysis.defects sets the defects observable's parameters, but analysis.observables does not name defects
surface: {kind: sphere, radius: 9 um}
effects:
  growth: {rate: 3 um/h}
  division: {length: 6 um}
  contact: {stiffness: 4 MPa}
initial: {kind: single}
stop: {coverage: 1.0}
analysis:
  defects: {radius: 4 um}
  observables: [order]
