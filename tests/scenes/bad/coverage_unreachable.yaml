# expect: 5:8: stop.coverage = 5 cannot be reached
surface: {kind: sphere, radius: 14 um}
effects: {growth: {}, division: {}, contact: {}}
initial: {kind: single}
stop: {coverage: 5}
