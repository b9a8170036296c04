# expect: 65 :8:5: error: learned fact for axis 1, but the scenario has 1 axes
# scenario: scenario.yaml
kbc_learned: 1
rule_base: paper
template: experience
slots: [axis, k, count, last_c, last_dc, err_hold, err_trend]
facts:
  - [1, 299, 3, 1.5, 0.1, 0.04, 0.01]
