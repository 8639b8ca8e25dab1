# expect: 4:25: initial cell 0 lies 100 um from the centre, off the sphere of radius 14 um
surface: {kind: sphere, radius: 14 um}
effects: {growth: {}, division: {}, contact: {}}
initial: {kind: single, position: [100 um, 0 um, 0 um]}
stop: {coverage: 1.0}
