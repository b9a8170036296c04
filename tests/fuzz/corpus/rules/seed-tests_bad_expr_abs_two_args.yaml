# expect: 65 :8:9: error: 'abs' takes 1 argument, got 2
kbc: 1
templates: {node: {e: 0, c: 0, done: 0}}
rules:
  - name: r
    match: {n: node}
    if:
      - abs(n.e, n.c) > 1
    then: [{set: {n.done: 1}}]
