# expect: 65 :8:25: error: unexpected ')' after the expression
kbc: 1
templates: {node: {e: 0, done: 0}}
parameters: {eps: 0.01}
rules:
  - name: converged
    match: {n: node}
    if: "abs(n.e) <= eps)"
    then: [{set: {n.done: 1}}]
