# expect: 65 :5:5: error: missing required key 'name'
kbc: 1
templates: {node: {c: 0}}
rules:
  - match: {n: node}
    then: [{set: {n.c: 1}}]
