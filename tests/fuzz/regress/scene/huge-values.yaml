surface: {kind: sphere, radius: 14 um}
effects: {growth: {}}
initial: {kind: single, position: [0 um, 0 um, 0 um]}
stop: {coverage: 1e300}
cells: {drag: 1e300 GPa*h}
