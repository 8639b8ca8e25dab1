# expect: 5:8: stop.coverage cannot be reached with effects.growth.rate 0 um/h (the cells' area never grows, and the initial cells cover 0.00133): give effects.growth a rate above 0, or a stop on time or steps
surface: {kind: sphere, radius: 14 um}
effects: {growth: {rate: 0 um/h}, division: {}, contact: {}}
initial: {kind: single}
stop: {coverage: 0.5}
