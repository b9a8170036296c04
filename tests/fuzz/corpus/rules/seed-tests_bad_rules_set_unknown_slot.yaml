# expect: 65 :8:15: error: template 'node' has no slot 'dnoe' (did you mean 'done'?)
kbc: 1
templates: {node: {e: 0, done: 0}}
rules:
  - name: r
    match: {n: node}
    then:
      - set: {n.dnoe: 1}
