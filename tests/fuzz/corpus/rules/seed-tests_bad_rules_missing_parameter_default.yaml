# expect: 65 :4:6: error: missing required key 'default'
kbc: 1
parameters:
  K: {range: "(0, 1)", doc: the step size}
templates: {node: {c: 0}}
rules:
  - name: r
    match: {n: node}
    then: [{set: {n.c: K}}]
