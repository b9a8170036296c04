# The tests of your first rule (rules/README.md, "Your first rule"): copied beside the edited copy of
# rules/paper.yaml, so `rules:` names that copy, relative to this file. Run: kbc test my/first_rule_test.yaml
rules: paper.yaml
functions:
  predict: "x1"            # X̂ = c: the error predicted at augment c is c - target
  ask_operator: "x2 * 2"   # declared by paper.yaml, so every test file gives it
tests:
  - name: the search starts at the last augment plus its last change
    facts:
      - sample: {axis: 0, k: 8, target: 2.5}
      - node: {axis: 0, k: 7}
      - experience: {axis: 0, k: 7, count: 3, last_c: 2.25, last_dc: 0.25}
    expect:
      fired: [new_sample, start_from_trend, converged, learn_from_sample]
      slots:
        - {fact: 1, a: 1.99, b: 3.01, c: 2.5, iter: 0, done: 1}

  - name: an interval that does not bracket the solution is widened, and the search converges
    facts:
      - sample: {axis: 0, k: 8, target: 10}
      - node: {axis: 0, k: 7}
      - experience: {axis: 0, k: 7, count: 3, last_c: 1, last_dc: 0.5}
    expect:
      includes: [start_from_trend, back_to_upper_ancestor, increase, converged]
      not_fired: [timeout]
      slots:
        - fact: 1
          c: {value: 10, tolerance: 0.01}
          done: 1

  - name: with a single augment learned there is no trend yet, and the search starts at the root
    parameters: {eps: 100}
    facts:
      - sample: {axis: 0, k: 8, target: 2.5}
      - node: {axis: 0, k: 7}
      - experience: {axis: 0, k: 7, count: 1, last_c: 2.25}
    expect:
      fired: [new_sample, start_at_root, converged, learn_from_sample]
      slots:
        - {fact: 1, a: -30, b: 30, c: 0}
