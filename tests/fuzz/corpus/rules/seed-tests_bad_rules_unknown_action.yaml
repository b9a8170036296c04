# expect: 65 :8:9: error: unknown action 'sett' (did you mean 'set'?)
kbc: 1
templates: {node: {c: 0}}
rules:
  - name: r
    match: {n: node}
    then:
      - sett: {n.c: 1}
