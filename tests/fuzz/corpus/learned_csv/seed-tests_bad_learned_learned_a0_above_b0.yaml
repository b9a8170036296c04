# expect: 65 :5:18: error: requirement 'a0 < b0' does not hold (a0 = 50, b0 = 30)
# scenario: scenario.yaml
kbc_learned: 1
rule_base: paper
parameters: {a0: 50}
facts: []
