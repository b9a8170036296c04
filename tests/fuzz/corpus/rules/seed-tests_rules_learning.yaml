# Rule tests for the learned start node of rules/paper.yaml (Section III.C) and the learning rule.
rules: ../../rules/paper.yaml
functions:
  predict: "x1"   # the error at c is c - target
  ask_operator: "x2"
tests:
  - name: with learn_start 0 the start node is always the root, whatever was learned
    facts:
      - sample: {axis: 0, k: 1, target: 3.1}
      - node: {axis: 0, k: 0}
      - experience: {axis: 0, count: 10, last_c: 3, last_dc: 0.1, err_hold: 0.04, err_trend: 0.0001}
    expect:
      includes: [new_sample, start_at_root]
      not_fired: [start_from_experience]

  - name: start_from_experience starts at last c + last change when that guess has done better
    parameters: {learn_start: 1}
    facts:
      - sample: {axis: 0, k: 1, target: 3.1}
      - node: {axis: 0, k: 0}
      - experience: {axis: 0, count: 10, last_c: 3, last_dc: 0.1, err_hold: 0.04, err_trend: 0.0001}
    expect:
      includes: [new_sample, start_from_experience, converged]
      not_fired: [start_at_root, increase, decrease]
      slots:
        - {fact: 1, learned: 1, c: {value: 3.1, tolerance: 1e-12}, a: {value: 3.05, tolerance: 1e-12}, b: {value: 3.15, tolerance: 1e-12}}

  - name: start_from_experience holds c when holding has done better than the trend
    parameters: {learn_start: 1, eps: 1e-6}
    facts:
      - sample: {axis: 0, k: 1, target: 3.0}
      - node: {axis: 0, k: 0}
      - experience: {axis: 0, count: 10, last_c: 3, last_dc: 0.1, err_hold: 0.0001, err_trend: 0.04}
    expect:
      includes: [start_from_experience, converged]
      slots:
        - {fact: 1, c: 3}

  - name: too little experience falls back to the root
    parameters: {learn_start: 1}
    facts:
      - sample: {axis: 0, k: 1, target: 3.1}
      - node: {axis: 0, k: 0}
      - experience: {axis: 0, count: 2}
    expect:
      includes: [start_at_root]
      not_fired: [start_from_experience]

  - name: a learned node that does not bracket the solution moves back to wider ancestors, then forward
    parameters: {learn_start: 1}
    facts:
      - sample: {axis: 0, k: 1, target: 5}
      - node: {axis: 0, k: 0}
      - experience: {axis: 0, count: 10, last_c: 3, last_dc: 0.1, err_hold: 0.04, err_trend: 0.0001}
    expect:
      includes: [start_from_experience, back_to_upper_ancestor, back_to_upper_ancestor, back_to_upper_ancestor, converged]
      not_fired: [back_to_lower_ancestor]
      slots:
        - {fact: 1, back: 3, c: {value: 5, tolerance: 0.01}}

  - name: back_to_lower_ancestor widens below when even the lower end predicts too high
    parameters: {learn_start: 1}
    facts:
      - sample: {axis: 0, k: 1, target: 1}
      - node: {axis: 0, k: 0}
      - experience: {axis: 0, count: 10, last_c: 3, last_dc: 0.1, err_hold: 0.04, err_trend: 0.0001}
    expect:
      includes: [back_to_lower_ancestor, converged]
      not_fired: [back_to_upper_ancestor]

  - name: learn_from_sample updates the experience once per finished search
    runs: 2
    facts:
      - sample: {axis: 0, k: 5}
      - node: {axis: 0, k: 5, c: 2, done: 1}
      - experience: {axis: 0, k: 4, count: 3, last_c: 1.5, last_dc: 0.4, err_hold: 0.1, err_trend: 0.05}
    expect:
      fired: [learn_from_sample]
      slots:
        - fact: 2
          k: 5
          count: 4
          last_c: 2
          last_dc: 0.5
          err_hold: {value: 0.175, tolerance: 1e-12}
          err_trend: {value: 0.03, tolerance: 1e-12}
