# expect: 65 :9:5: error: a second learned fact for axis 0 (the first is at line 8)
# scenario: scenario.yaml
kbc_learned: 1
rule_base: paper
template: experience
slots: [axis, k, count, last_c, last_dc, err_hold, err_trend]
facts:
  - [0, 299, 3, 1.5, 0.1, 0.04, 0.01]
  - [0, 299, 5, 1.5, 0.1, 0.04, 0.01]
