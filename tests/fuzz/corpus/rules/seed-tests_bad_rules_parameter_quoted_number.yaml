# expect: 65 :4:16: error: parameter 'K' default must be a number, got the quoted text "0.6"
kbc: 1
parameters:
  K: {default: "0.6", range: "(0, 1)"}
templates: {node: {c: 0}}
rules:
  - name: r
    match: {n: node}
    then: [{set: {n.c: K}}]
