# expect: 6:51: observables: unknown value 'stress'
surface: {kind: sphere, radius: 14 um}
effects: {growth: {}}
initial: {kind: single}
stop: {coverage: 1.0}
analysis: {coverages: [0.2], observables: [order, stress]}
