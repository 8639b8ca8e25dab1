# expect: 4:3: unknown key 'radios' in surface (did you mean 'radius'?)
surface:
  kind: sphere
  radios: 14 um
effects: {growth: {}}
initial: {kind: single}
stop: {coverage: 1.0}
