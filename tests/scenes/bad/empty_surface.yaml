# expect: 2:9: surface is empty: missing key 'kind'
surface:
effects: {growth: {}}
initial: {kind: single}
stop: {cells: 10}
