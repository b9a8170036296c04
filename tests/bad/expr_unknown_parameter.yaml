# expect: 65 :8:21: error: unknown name 'epsilon' (did you mean 'eps'?)
kbc: 1
templates: {node: {e: 0, done: 0}}
parameters: {eps: 0.01}
rules:
  - name: r
    match: {n: node}
    if: abs(n.e) <= epsilon
    then: [{set: {n.done: 1}}]
