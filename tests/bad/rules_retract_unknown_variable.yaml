# expect: 65 :8:22: error: retract of unknown variable 'nn' (did you mean 'n'?)
kbc: 1
templates: {node: {e: 0, done: 0}}
rules:
  - name: r
    match: {n: node}
    if: n.e < 0
    then: [{retract: nn}]
