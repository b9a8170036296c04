# expect: 65 :7:9: error: unknown function 'absolute'
kbc: 1
templates: {node: {e: 0, done: 0}}
rules:
  - name: r
    match: {n: node}
    if: absolute(n.e) <= 1
    then: [{set: {n.done: 1}}]
