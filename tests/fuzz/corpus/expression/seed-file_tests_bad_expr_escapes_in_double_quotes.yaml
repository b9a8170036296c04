# expect: 65 :9:28: error: template 'node' has no slot 'cc'
# The escapes \t take two characters in the file but one in the expression: the column must still
# point at the bad slot.
kbc: 1
templates: {node: {e: 0, c: 0, done: 0}}
rules:
  - name: r
    match: {n: node}
    if: "n.done == 0 &&\t\tn.cc > 1"
    then: [{set: {n.done: 1}}]
