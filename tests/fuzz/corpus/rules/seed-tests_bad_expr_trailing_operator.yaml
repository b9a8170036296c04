# expect: 65 :7:15: error: expression ends where a value was expected
kbc: 1
templates: {node: {e: 0, done: 0}}
rules:
  - name: r
    match: {n: node}
    if: ['n.e <']
    then: [{set: {n.done: 1}}]
