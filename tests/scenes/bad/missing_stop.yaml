# expect: 2:1: missing key 'stop' in the scene
surface: {kind: plane}
effects: {growth: {}}
initial: {kind: single}
