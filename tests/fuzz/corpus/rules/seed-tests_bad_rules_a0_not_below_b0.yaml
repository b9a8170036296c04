# expect: 65 :11:5: error: requirement 'a0 < b0' does not hold (a0 = 30, b0 = 30)
kbc: 1
templates: {node: {c: 0}}
parameters:
  K: {default: 0.6, range: "(0, 1)"}
  eps: {default: 0.01, range: "(0, inf)"}
  a0: {default: 30}
  b0: {default: 30}
  N: {default: 60, range: "[1, inf)", integer: true}
require:
  - check: a0 < b0
    message: the lower bound a0 must be below the upper bound b0
rules:
  - name: r
    match: {n: node}
    then: [{set: {n.c: K * eps * a0 * b0 * N}}]
