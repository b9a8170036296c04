# Rule tests for the search rules of rules/paper.yaml (run with `kbc test tests/rules/*.yaml`).
# predict(axis, c) is the affine model X̂ = y0 + g c of each test's own functions below.
rules: ../../rules/paper.yaml
functions:
  predict: "x1"            # y0 = 0, g = 1: the error at c is c - target
  ask_operator: "x2 * 2"
tests:
  - name: new_sample starts at the root node and predicts there
    parameters: {eps: 100}
    facts:
      - sample: {axis: 0, k: 1, target: 5}
      - node: {axis: 0, k: 0}
    expect:
      fired: [new_sample, start_at_root, converged]
      slots:
        - {fact: 1, a: -30, b: 30, c: 0, e: -5, k: 1, done: 1}

  - name: increase searches the upper subinterval [c, b] with c = b - (b - c) K
    parameters: {N: 1}
    facts:
      - sample: {axis: 0, k: 1, target: 10}
      - node: {axis: 0, k: 0}
    expect:
      includes: [new_sample, start_at_root, increase, remember_best, timeout]
      slots:
        - {fact: 1, a: 0, c: 12, best_c: 12, best_e: 2, iter: 1, dir: 1}

  - name: decrease searches the lower subinterval [a, c] with c = a + (c - a) K
    parameters: {N: 1}
    facts:
      - sample: {axis: 0, k: 1, target: -10}
      - node: {axis: 0, k: 0}
    expect:
      includes: [decrease]
      not_fired: [increase]
      slots:
        - {fact: 1, b: 0, c: -12, dir: -1}

  - name: converged stops as soon as |e| <= eps and keeps c
    facts:
      - sample: {axis: 0, k: 1, target: 0.005}
      - node: {axis: 0, k: 0}
    expect:
      fired: [new_sample, start_at_root, converged]
      slots:
        - {fact: 1, c: 0, done: 1}

  - name: the search converges within eps of the root of the affine model
    facts:
      - sample: {axis: 0, k: 1, target: 3.3}
      - node: {axis: 0, k: 0}
    expect:
      includes: [converged]
      not_fired: [timeout]
      slots:
        - fact: 1
          c: {value: 3.3, tolerance: 0.01}
          done: 1

  - name: remember_best keeps the augment with the smallest |e| seen
    parameters: {N: 2}
    facts:
      - sample: {axis: 0, k: 1, target: 100}
      - node: {axis: 0, k: 0}
    expect:
      includes: [increase, remember_best, increase, remember_best]
      slots:
        - {fact: 1, best_c: {value: 19.2, tolerance: 1e-9}}

  - name: new_sample does not restart the search for the same sample
    runs: 2
    facts:
      - sample: {axis: 0, k: 1, target: 0.001}
      - node: {axis: 0, k: 0}
    expect:
      fired: [new_sample, start_at_root, converged]
