# expect: 65 :8:36: error: expected ',' or ')' in call of 'abs'
kbc: 1
templates: {node: {e: 0, done: 0}}
parameters: {eps: 0.01}
rules:
  - name: converged
    match: {n: node}
    if: [n.done == 0, abs(n.e <= eps]
    then: [{set: {n.done: 1}}]
