# expect: 65 :9:16: error: 'clamp' takes 3 arguments, got 2
kbc: 1
templates: {node: {e: 0, c: 0, done: 0}}
rules:
  - name: r
    match: {n: node}
    then:
      - set:
          n.c: clamp(n.c, 30)
