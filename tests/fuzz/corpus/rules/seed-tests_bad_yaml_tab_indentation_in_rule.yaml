# expect: 65 :6:1: error: tab
kbc: 1
templates: {node: {c: 0}}
rules:
  - name: r
	  match: {n: node}
    then: [{set: {n.c: 1}}]
