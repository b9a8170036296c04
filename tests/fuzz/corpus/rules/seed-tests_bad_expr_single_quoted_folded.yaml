# expect: 65 :8:21: error: template 'node' has no slot 'cc'
kbc: 1
templates: {node: {e: 0, c: 0, done: 0}}
rules:
  - name: r
    match: {n: node}
    if: 'n.done == 0 &&
         n.e > 0 && n.cc > 1'
    then: [{set: {n.done: 1}}]
