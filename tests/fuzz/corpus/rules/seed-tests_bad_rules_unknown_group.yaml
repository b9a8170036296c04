# expect: 65 :7:12: error: unknown group 'serch' (did you mean 'search'?)
kbc: 1
templates: {node: {e: 0, done: 0}}
groups: [start, search]
rules:
  - name: r
    group: serch
    match: {n: node}
    then: [{set: {n.done: 1}}]
