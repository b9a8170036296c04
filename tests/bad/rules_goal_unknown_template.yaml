# expect: 65 :4:24: error: unknown template 'nod' (did you mean 'node'?)
kbc: 1
templates: {node: {e: 0, done: 0}}
goals: {start: {args: [nod]}}
rules:
  - name: r
    match: {n: node}
    if: n.e < 0
    then: [{set: {n.done: 1}}]
