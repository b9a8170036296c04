# expect: 65 :7:20: error: number '1e-400' is too small to represent
kbc: 1
templates: {node: {e: 0, done: 0}}
rules:
  - name: r
    match: {n: node}
    if: abs(n.e) < 1e-400
    then: [{set: {n.done: 1}}]
