# expect: 65 :5:19: error: function 'predict' args must be a number, got 'two'
# The call below is not reported again: its arity is unknown, not wrong.
kbc: 1
functions:
  predict: {args: two}
templates: {node: {axis: 0, c: 0}}
rules:
  - name: r
    match: {n: node}
    then:
      - set: {n.c: predict(n.axis)}
