sweep: prec
scene:
  surface: {kind: sphere, radius: 9 um}
  effects: {growth: {}, division: {length: 3 um}, contact: {}}
  initial: {kind: single}
  integrator: {dt: 0.1 s}
  stop: {coverage: 0.5}
  analysis: {coverages: [0.25, 0.5], slices: 6, observables: [order]}
precision: {observable: [S, S_aw], frame: {coverage: 0.5}, slices: upper-half, standard_error: 0.05, seeds: {pilot: 2, max: 4}}
cases:
  - set: {effects.growth.spread: 0.3}
  - set: {effects.growth.spread: 0.5}
    precision: {observable: S, frame: {time: 1 h}, slices: {from: 1, to: 2}, relative_error: 5%, seeds: {pilot: 3, max: 5, first: 9}}
  - set: {effects.growth.spread: 0.5}
    precision: {observable: S, frame: {coverage: 0.5}, standard_error: 0.1, seeds: {pilot: 2, max: 3}}
