# expect: 65 :11:18: error: rule 'drop': retract of 'n', a 'node' fact
kbc: 1
templates:
  sample: {axis: 0, k: -1, desired: 0, target: 0}
  node: {axis: 0, c: 0}
controller: {sample: sample, answer: node}
rules:
  - name: drop
    match: {n: node}
    then:
      - retract: n
