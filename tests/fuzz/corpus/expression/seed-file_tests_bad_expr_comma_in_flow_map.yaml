# expect: 65 :7:32: error: quote the expression
kbc: 1
templates: {node: {e: 0, c: 0}}
rules:
  - name: r
    match: {n: node}
    then: [{set: {n.c: clamp(n.e, 0, 1)}}]
