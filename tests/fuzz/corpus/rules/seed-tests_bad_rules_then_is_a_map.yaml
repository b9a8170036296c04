# expect: 65 :7:11: error: then must be a non-empty list of actions
kbc: 1
templates: {node: {c: 0}}
rules:
  - name: r
    match: {n: node}
    then: {set: {n.c: 1}}
