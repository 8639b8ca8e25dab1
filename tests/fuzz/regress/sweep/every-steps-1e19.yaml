sweep: x
scene: {surface: {kind: plane}, effects: {growth: {}}, initial: {kind: single}, stop: {cells: 10}}
checkpoint: {every_steps: 1e19, every_seconds: inf}
axes: {seed: [1]}
