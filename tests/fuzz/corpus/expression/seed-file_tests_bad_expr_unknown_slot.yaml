# expect: 65 :9:20: error: template 'node' has no slot 'axsi' (did you mean 'axis'?)
kbc: 1
templates:
  sample: {axis: 0, k: 0}
  node: {axis: 0, k: -1}
rules:
  - name: r
    match: {s: sample, n: node}
    if: [s.axis == n.axsi]
    then: [{set: {n.k: s.k}}]
