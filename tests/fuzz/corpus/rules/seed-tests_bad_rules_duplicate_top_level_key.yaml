# expect: 65 :8:1: error: duplicate key 'templates'
kbc: 1
templates: {node: {c: 0}}
rules:
  - name: r
    match: {n: node}
    then: [{set: {n.c: 1}}]
templates: {sample: {k: 0}}
