sweep: x
scene: {surface: {kind: plane}, effects: {growth: {}}, initial: {kind: single}, stop: {cells: 10}}
axes: {seed: {from: 1, to: 99999999999999999999}}
