# expect: 65 :10:25: error: template 'node' has no slot 'axsi' (did you mean 'axis'?)
kbc: 1
templates:
  sample: {axis: 0}
  node: {axis: 0, c: 0}
rules:
  - name: make_node
    match: {s: sample}
    then:
      - assert: {node: {axsi: s.axis}}
