# expect: 65 :5:3: error: rules must be a list of rules
kbc: 1
templates: {node: {c: 0}}
rules:
  r:
    match: {n: node}
    then: [{set: {n.c: 1}}]
