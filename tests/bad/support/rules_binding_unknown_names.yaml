# A valid rule base whose controller bindings name a template and a function it lacks (answer: nod,
# predict: predcit); referred to by ../scenario_binding_to_unknown_template.yaml. Valid on its own.
kbc: 1
name: paper
description: decision-tree search for the reference augment (Section III.A-B)

templates:
  # Written by the controller every sample, one per axis.
  sample: {axis: 0, k: -1, desired: 0, target: 0}
  # The search node of one axis: interval [a, b], augment c, predicted error e at c.
  node: {axis: 0, k: -1, a: 0, b: 0, c: 0, e: 0, target: 0, iter: 0, best_c: 0, best_e: 0, done: 1}

parameters:
  K: {default: 0.6, range: "(0, 1)", doc: "weighting factor: the step size of the search"}
  eps: {default: 0.01, range: "(0, inf)", doc: "error tolerance: stop when |e| <= eps"}
  a0: {default: -30, doc: "lower bound of the augment"}
  b0: {default: 30, doc: "upper bound of the augment"}
  N: {default: 60, range: "[1, inf)", integer: true, doc: "iterations before the timeout rule stops the search"}

require:
  - check: a0 < b0
    message: the lower bound a0 must be below the upper bound b0
  - check: a0 < 0 && 0 < b0
    message: the root node's augment c = 0 must lie inside (a0, b0)

functions:
  predict: {args: 2, doc: "predicted output X(k+d|k) of axis when its reference is Xd(k) + augment"}

groups: [start, search]

# How the knowledge-based controller reads and writes working memory.
controller:
  sample: sample
  answer: nod
  augment: c
  predict: predcit
  iterations: iter
  error: e
  best: best_c

rules:
  - name: start_at_root
    group: start
    doc: a new sample starts the search at the root node ([a0, b0], c = 0), not modifying the reference
    match: {s: sample, n: node}
    if: [n.axis == s.axis, n.k != s.k]
    then:
      - set:
          n.k: s.k
          n.target: s.target
          n.a: a0
          n.b: b0
          n.c: 0
          n.iter: 0
          n.e: predict(n.axis, 0) - s.target
          n.best_c: 0
          n.best_e: n.e
          n.done: 0

  - name: remember_best
    group: search
    salience: 40
    doc: keep the augment with the smallest |e| seen so far, for the timeout rule
    match: {n: node}
    if: [n.done == 0, abs(n.e) < abs(n.best_e)]
    then:
      - set: {n.best_c: n.c, n.best_e: n.e}

  - name: converged
    group: search
    salience: 30
    doc: "|e| <= eps: keep the reference and stop the iterative operation"
    match: {n: node}
    if: [n.done == 0, abs(n.e) <= eps]
    then:
      - set: {n.done: 1}

  - name: timeout
    group: search
    salience: 20
    counter: timeouts
    doc: the search took N iterations without |e| <= eps; stop and take the best c seen
    match: {n: node}
    if: [n.done == 0, abs(n.e) > eps, n.iter >= N]
    then:
      - set: {n.c: n.best_c, n.e: n.best_e, n.done: 1}

  - name: increase
    group: search
    salience: 10
    doc: "output predicted too low (e < 0): search the upper subinterval [c, b], c = b - (b - c) K"
    match: {n: node}
    if: [n.done == 0, n.e < 0, abs(n.e) > eps, n.iter < N]
    then:
      - set:
          n.a: n.c
          n.c: n.b - (n.b - n.c) * K
          n.iter: n.iter + 1
          n.e: predict(n.axis, n.c) - n.target

  - name: decrease
    group: search
    salience: 10
    doc: "output predicted too high (e > 0): search the lower subinterval [a, c], c = a + (c - a) K"
    match: {n: node}
    if: [n.done == 0, n.e > 0, abs(n.e) > eps, n.iter < N]
    then:
      - set:
          n.b: n.c
          n.c: n.a + (n.b - n.a) * K
          n.iter: n.iter + 1
          n.e: predict(n.axis, n.c) - n.target
