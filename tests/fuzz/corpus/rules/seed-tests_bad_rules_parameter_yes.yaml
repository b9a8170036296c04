# expect: 65 :4:6: error: parameter 'K' default must be a number, got 'yes'
kbc: 1
parameters:
  K: yes
templates: {node: {c: 0}}
rules:
  - name: r
    match: {n: node}
    then: [{set: {n.c: K}}]
