# expect: 65 :8:5: error: unknown key 'msg'
kbc: 1
parameters:
  a0: {default: -30}
  b0: {default: 30}
require:
  - check: a0 < b0
    msg: the lower bound must be below the upper bound
templates: {node: {c: 0}}
rules:
  - name: r
    match: {n: node}
    then: [{set: {n.c: a0}}]
