# expect: 65 :9:11: error: '='
kbc: 1
templates: {node: {e: 0, c: 0, done: 0}}
rules:
  - name: r
    match: {n: node}
    if: |
      n.done == 0 &&
      n.c = 0
    then: [{set: {n.done: 1}}]
