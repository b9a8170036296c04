# expect: 65 :4:31: error: duplicate key 'c'
kbc: 1
templates:
  node: {axis: 0, c: 0, e: 0, c: 1}
rules:
  - name: r
    match: {n: node}
    then: [{set: {n.c: 1}}]
