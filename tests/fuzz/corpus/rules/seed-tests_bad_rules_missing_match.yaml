# expect: 65 :5:5: error: missing required key 'match'
kbc: 1
templates: {node: {c: 0, done: 0}}
rules:
  - name: no_patterns
    if: n.done == 0
    then: [{set: {n.c: 1}}]
