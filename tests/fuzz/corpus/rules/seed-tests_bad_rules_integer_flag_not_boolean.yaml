# expect: 65 :4:29: error: parameter 'N' integer must be true or false
kbc: 1
parameters:
  N: {default: 60, integer: yes}
templates: {node: {c: 0}}
rules:
  - name: r
    match: {n: node}
    then: [{set: {n.c: N}}]
