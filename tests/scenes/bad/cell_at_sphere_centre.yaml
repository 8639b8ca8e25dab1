# expect: 4:23: initial cell 1 lies 0 um from the centre, off the sphere of radius 14 um
surface: {kind: sphere, radius: 14 um}
effects: {growth: {}, division: {}, contact: {}}
initial: {kind: list, cells: [{position: [0 um, 0 um, 14 um]}, {position: [0 um, 0 um, 0 um]}]}
stop: {coverage: 1.0}
