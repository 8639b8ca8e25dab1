sweep: prec
scene:
  surface: {kind: sphere, radius: 9 um}
  effects: {growth: {}, division: {length: 3 um}, contact: {}}
  initial: {kind: single}
  stop: {coverage: 0.5}
axes: {seed: {from: 1, to: 3}}
precision: {observable: S, frame: {coverage: 0.5}, standard_error: 0, relative_error: 120%, seeds: {pilot: 9, max: 3, first: -1}}
cases:
  - precision: {observable: [], frame: {}, slices: {from: 3, to: 1}, standard_error: x}
  - precision: [1, 2]
