# expect: 10:27: analysis.defects.spacing = 3 um is coarser than the radius 2 um
surface: {kind: sphere, radius: 9 um}
effects:
  growth: {rate: 3 um/h}
  division: {length: 6 um}
  contact: {stiffness: 4 MPa}
initial: {kind: single}
stop: {coverage: 1.0}
analysis:
  defects: {radius: 2 um, spacing: 3 um}
  observables: [order, defects]
