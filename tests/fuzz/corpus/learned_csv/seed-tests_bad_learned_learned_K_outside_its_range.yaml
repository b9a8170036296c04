# expect: 65 :5:17: error: parameter K = 1.5 is outside its range (0, 1)
# scenario: scenario.yaml
kbc_learned: 1
rule_base: paper
parameters: {K: 1.5}
facts: []
