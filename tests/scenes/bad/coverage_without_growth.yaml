# expect: 5:8: stop.coverage cannot be reached without effects.growth
surface: {kind: sphere, radius: 14 um}
effects: {contact: {}}
initial: {kind: single}
stop: {coverage: 0.5}
