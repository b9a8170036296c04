# expect: 65 :7:9: error: unknown variable 'm' (did you mean 'n'?)
kbc: 1
templates: {node: {e: 0, done: 0}}
rules:
  - name: r
    match: {n: node}
    if: m.e < 0
    then: [{set: {n.done: 1}}]
