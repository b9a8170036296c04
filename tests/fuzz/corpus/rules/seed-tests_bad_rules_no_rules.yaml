# expect: 65 :4:8: error: the rule base has no rules
kbc: 1
templates: {node: {c: 0}}
rules: []
