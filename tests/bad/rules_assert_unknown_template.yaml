# expect: 65 :8:22: error: assert of unknown template 'nod' (did you mean 'node'?)
kbc: 1
templates: {node: {e: 0, done: 0}}
rules:
  - name: r
    match: {n: node}
    if: n.e < 0
    then: [{assert: {nod: {e: 1}}}]
