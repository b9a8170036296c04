# expect: 65 :6:5: error: unknown key 'priority'
kbc: 1
templates: {node: {c: 0}}
rules:
  - name: has_typo
    priority: 10
    match: {n: node}
    then: [{set: {n.c: 1}}]
