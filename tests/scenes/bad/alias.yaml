# expect: 2:7: YAML anchors are not supported
base: &b {kind: plane}
surface: *b
