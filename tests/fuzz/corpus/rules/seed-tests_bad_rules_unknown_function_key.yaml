# expect: 65 :4:22: error: unknown key 'arity'
kbc: 1
functions:
  predict: {args: 2, arity: 2}
templates: {node: {c: 0}}
rules:
  - name: r
    match: {n: node}
    then: [{set: {n.c: 1}}]
