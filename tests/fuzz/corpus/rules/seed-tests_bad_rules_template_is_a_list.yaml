# expect: 65 :4:9: error: template 'node' (a map of slot: default value) must be a map
kbc: 1
templates:
  node: [axis, c]
rules:
  - name: r
    match: {n: node}
    then: [{set: {n.c: 1}}]
