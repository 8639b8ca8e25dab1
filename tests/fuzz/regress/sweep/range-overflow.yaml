sweep: x
scene: {surface: {kind: plane}, effects: {growth: {}}, initial: {kind: single}, stop: {cells: 10}}
axes: {seed: {from: -9223372036854775808, to: 9223372036854775807}}
