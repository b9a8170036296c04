rules: ../../rules/paper.yaml    # required: the rule file, relative to this file (or absolute)
description: what these test     # optional, ignored
functions:                       # the host functions, as expressions over their arguments x0, x1, ...
  predict: "x1"
  ask_operator: "x2 * 2"
tests:                           # required, at least one
  - name: increase searches the upper subinterval      # required
    parameters: {N: 1}           # optional: parameter values, set before the facts are asserted
    facts:                       # optional: asserted in this order; fact 0, 1, ... below
      - sample: {axis: 0, k: 1, target: 10}            # {template: {slot: value, ...}}; others at defaults
      - node: {axis: 0, k: 0}
    runs: 1                      # optional: how many times the engine runs (1 to 10000; default 1)
    expect:                      # required; every key optional
      fired: [new_sample, start_at_root, increase, remember_best, timeout]   # exactly, in order
      includes: [increase, timeout]        # these fire in this order, others may fire between them
      not_fired: [decrease]                # none of these fires
      slots:                               # after the last run
        - {fact: 1, a: 0, c: 12}           # fact index, then slot: value (within 1e-9) ...
        - fact: 1
          c: {value: 12, tolerance: 0.001} # ... or slot: {value, tolerance}
      parameters: {K: 0.35}                # within 1e-9 relative
