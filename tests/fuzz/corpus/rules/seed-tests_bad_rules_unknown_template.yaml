# expect: 65 :6:16: error: unknown template 'nod' (did you mean 'node'?)
kbc: 1
templates: {node: {e: 0, done: 0}}
rules:
  - name: r
    match: {n: nod}
    if: n.e < 0
    then: [{set: {n.done: 1}}]
