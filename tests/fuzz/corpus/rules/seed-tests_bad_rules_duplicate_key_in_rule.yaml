# expect: 65 :9:5: error: duplicate key 'if'
kbc: 1
templates: {node: {c: 0, done: 0}}
rules:
  - name: r
    match: {n: node}
    if: [n.done == 0]
    then: [{set: {n.c: 1}}]
    if: [n.c > 5]
