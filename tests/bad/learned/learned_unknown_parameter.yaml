# expect: 65 :5:14: error: the rule base has no parameter 'epsilon' (did you mean 'eps'?)
# scenario: scenario.yaml
kbc_learned: 1
rule_base: paper
parameters: {epsilon: 0.001}
facts: []
