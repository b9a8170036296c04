# expect: 65 :11:9: error: host function 'predict' may be called only in actions, not in conditions
kbc: 1
templates: {node: {axis: 0, e: 0, c: 0, done: 0}}
functions:
  predict: {args: 2}
rules:
  - name: r
    match: {n: node}
    if:
      - n.done == 0
      - predict(n.axis, n.c) > 0
    then: [{set: {n.done: 1}}]
