# expect: 5:3: unknown key 'noize' in effects (did you mean 'noise'?)
surface: {kind: plane}
effects:
  growth: {}
  noize: {amplitude: 10 pN}
initial: {kind: single}
stop: {cells: 10}
