# Rule tests for the monitors of rules/paper.yaml: bound adjustment and the timeout with K modification.
# predict(axis, c) = c: the error at c is c - target, so a target above b0 = 30 cannot be reached.
rules: ../../rules/paper.yaml
functions:
  predict: "x1"
  ask_operator: "x2 * 2"   # the stand-in operator doubles the bound it is asked about
tests:
  - name: timeout after N iterations going one way takes the best c and lowers K toward K_low
    parameters: {N: 3, bound_action: 0}
    facts:
      - sample: {axis: 0, k: 1, target: 100}
      - node: {axis: 0, k: 0}
    expect:
      includes: [increase, increase, increase, timeout]
      slots:
        - {fact: 1, c: {value: 23.52, tolerance: 1e-9}, done: 1, turns: 0}
      parameters: {K: 0.35}

  - name: timeout after a search that kept turning raises K toward K_high
    parameters: {N: 6, K: 0.2, eps: 1e-9}
    facts:
      - sample: {axis: 0, k: 1, target: 3.3}
      - node: {axis: 0, k: 0}
    expect:
      includes: [increase, decrease, decrease, increase, decrease, increase, timeout]
      slots:
        - {fact: 1, turns: 4, iter: 6, done: 1}
      parameters: {K: 0.55}

  - name: stop_at_bound (bound_action 3) stops at the best c once c comes within delta of b0
    parameters: {bound_action: 3}
    facts:
      - sample: {axis: 0, k: 1, target: 100}
      - node: {axis: 0, k: 0}
    expect:
      includes: [stop_at_bound]
      not_fired: [timeout, widen_upper_bound]
      slots:
        - {fact: 1, done: 1, iter: 13, c: {value: 29.960817918, tolerance: 1e-8}}

  - name: widen_upper_bound (bound_action 1) widens b0 until the target is reached
    parameters: {bound_action: 1}
    facts:
      - sample: {axis: 0, k: 1, target: 100}
      - node: {axis: 0, k: 0}
    expect:
      includes: [widen_upper_bound, widen_upper_bound, converged]
      not_fired: [timeout, stop_at_bound]
      slots:
        - {fact: 1, done: 1, c: {value: 100, tolerance: 0.01}}
      parameters: {b0: 120}

  - name: widen_lower_bound widens a0 the same way below
    parameters: {bound_action: 1}
    facts:
      - sample: {axis: 0, k: 1, target: -50}
      - node: {axis: 0, k: 0}
    expect:
      includes: [widen_lower_bound, converged]
      parameters: {a0: -60}

  - name: ask_operator_upper (bound_action 2) takes the operator's bound once, then stops at it
    parameters: {bound_action: 2}
    facts:
      - sample: {axis: 0, k: 1, target: 100}
      - node: {axis: 0, k: 0}
    expect:
      includes: [ask_operator_upper, stop_at_bound]
      not_fired: [ask_operator_lower, widen_upper_bound]
      slots:
        - {fact: 1, asked: 1, done: 1}
      parameters: {b0: 60}

  - name: ask_operator_lower asks about a0 when c reaches it
    parameters: {bound_action: 2}
    facts:
      - sample: {axis: 0, k: 1, target: -45}
      - node: {axis: 0, k: 0}
    expect:
      includes: [ask_operator_lower, converged]
      parameters: {a0: -60}
