# expect: 65 :7:9: error: YAML syntax error
kbc: 1
templates: {node: {e: 0, done: 0}}
rules:
  - name: r
    match: {n: node}
    if: "abs(n.e) < 1
    then: [{set: {n.done: 1}}]
