# expect: 65 :2:6: error: unsupported rule-file format version 2
kbc: 2
templates: {node: {c: 0}}
rules:
  - name: r
    match: {n: node}
    then: [{set: {n.c: 1}}]
