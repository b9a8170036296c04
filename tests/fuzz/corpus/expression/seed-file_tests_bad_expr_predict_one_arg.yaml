# expect: 65 :11:16: error: 'predict' takes 2 arguments, got 1
kbc: 1
templates: {node: {axis: 0, e: 0, c: 0, done: 0}}
functions:
  predict: {args: 2}
rules:
  - name: r
    match: {n: node}
    then:
      - set:
          n.e: predict(n.c) - 1
