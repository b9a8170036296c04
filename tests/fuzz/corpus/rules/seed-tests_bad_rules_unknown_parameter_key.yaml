# expect: 65 :4:21: error: unknown key 'rnage' (did you mean 'range'?)
kbc: 1
parameters:
  K: {default: 0.6, rnage: "(0, 1)"}
templates: {node: {c: 0}}
rules:
  - name: r
    match: {n: node}
    then: [{set: {n.c: K}}]
