# expect: 65 :6:15: error: salience must be a number, got 'abc'
kbc: 1
templates: {node: {c: 0}}
rules:
  - name: r
    salience: abc
    match: {n: node}
    then: [{set: {n.c: 1}}]
