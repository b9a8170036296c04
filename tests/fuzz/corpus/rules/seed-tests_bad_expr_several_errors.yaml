# expect: 65 :10:21: error: unknown name 'eps2'
# The loader reports every bad expression, not just the first: the checker looks for the first
# expectation; run `kbc validate` on this file to see all four.
kbc: 1
templates: {node: {e: 0, c: 0, done: 0}}
parameters: {eps: 0.01}
rules:
  - name: r
    match: {n: node}
    if: [abs(n.e) > eps2, n.done = 0]
    then:
      - set: {n.c: n.c +, n.dnoe: 1}
