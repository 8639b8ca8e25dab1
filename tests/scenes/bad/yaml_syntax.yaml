# expect: 3:8: YAML syntax error
surface: {kind: plane
effects: {growth: {}}
