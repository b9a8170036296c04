# expect: 65 :8:14: error: learned fact: slot 'count' = -3 is outside its range [0, inf)
# scenario: scenario.yaml
kbc_learned: 1
rule_base: paper
template: experience
slots: [axis, k, count, last_c, last_dc, err_hold, err_trend]
facts:
  - [0, 299, -3, 1.5, 0.1, 0.04, 0.01]
