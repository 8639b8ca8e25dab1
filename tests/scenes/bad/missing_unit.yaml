# expect: 4:11: radius: missing unit: expected a length, such as '14 um'
surface:
  kind: sphere
  radius: 14
effects: {growth: {}}
initial: {kind: single}
stop: {coverage: 1.0}
