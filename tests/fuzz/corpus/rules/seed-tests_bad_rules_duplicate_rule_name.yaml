# expect: 65 :8:11: error: rule 'r' is defined twice
kbc: 1
templates: {node: {c: 0}}
rules:
  - name: r
    match: {n: node}
    then: [{set: {n.c: 1}}]
  - name: r
    match: {n: node}
    then: [{set: {n.c: 2}}]
