# A rule base with one bad expression, referred to by ../scenario_rules_file_invalid.yaml: the
# scenario's diagnostics must name this file and the line in it.
kbc: 1
templates: {node: {c: 0, e: 0}}
parameters:
  K: {default: 0.6, range: "(0, 1)"}
  eps: {default: 0.01, range: "(0, inf)"}
  a0: {default: -30}
  b0: {default: 30}
  N: {default: 60, range: "[1, inf)", integer: true}
rules:
  - name: r
    match: {n: node}
    if: abs(n.e) > epss
    then: [{set: {n.c: K}}]
