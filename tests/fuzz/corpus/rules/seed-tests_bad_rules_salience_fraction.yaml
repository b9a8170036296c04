# expect: 65 :6:15: error: salience must be a whole number, got '2.5'
kbc: 1
templates: {node: {c: 0}}
rules:
  - name: r
    salience: 2.5
    match: {n: node}
    then: [{set: {n.c: 1}}]
