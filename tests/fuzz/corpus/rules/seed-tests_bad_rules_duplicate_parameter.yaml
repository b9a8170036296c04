# expect: 65 :6:3: error: duplicate key 'K'
kbc: 1
parameters:
  K: {default: 0.6, range: "(0, 1)"}
  eps: {default: 0.01}
  K: {default: 0.9, range: "(0, 1)"}
templates: {node: {c: 0}}
rules:
  - name: r
    match: {n: node}
    then: [{set: {n.c: K}}]
