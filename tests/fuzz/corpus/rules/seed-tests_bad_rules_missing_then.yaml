# expect: 65 :5:5: error: missing required key 'then'
kbc: 1
templates: {node: {c: 0, done: 0}}
rules:
  - name: no_actions
    match: {n: node}
    if: n.done == 0
