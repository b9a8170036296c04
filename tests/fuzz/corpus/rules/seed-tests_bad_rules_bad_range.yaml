# expect: 65 :4:28: error: parameter 'K' range '(1, 0)' is not a valid interval
kbc: 1
parameters:
  K: {default: 0.6, range: "(1, 0)"}
templates: {node: {c: 0}}
rules:
  - name: r
    match: {n: node}
    then: [{set: {n.c: K}}]
