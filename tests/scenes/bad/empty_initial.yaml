# expect: 4:9: initial is empty: missing key 'kind'
surface: {kind: plane}
effects: {growth: {}}
initial:
stop: {cells: 10}
