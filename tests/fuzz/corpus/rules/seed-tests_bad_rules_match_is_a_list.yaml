# expect: 65 :6:12: error: match (variable: template) must be a map
kbc: 1
templates: {node: {c: 0}}
rules:
  - name: r
    match: [n, node]
    then: [{set: {n.c: 1}}]
