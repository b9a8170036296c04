# expect: 65 :5:16: error: parameter 'K' default 2 is outside its range [-1e+300, 1]
kbc: 1
templates: {node: {c: 0}}
parameters:
  K: {default: 2, range: "[-1e300, 1]"}
  eps: {default: 0.01, range: "(0, inf)"}
  a0: {default: -30}
  b0: {default: 30}
  N: {default: 60, range: "[1, inf)", integer: true}
require:
  - check: a0 < b0
    message: the lower bound a0 must be below the upper bound b0
rules:
  - name: r
    match: {n: node}
    then: [{set: {n.c: K * eps * a0 * b0 * N}}]
