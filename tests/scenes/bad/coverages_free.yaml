# expect: 6:12: analysis.coverages needs a bounded surface
surface: {kind: plane}
effects: {growth: {}, division: {}}
initial: {kind: single}
stop: {cells: 10}
analysis: {coverages: [0.2], every: 1 h}
