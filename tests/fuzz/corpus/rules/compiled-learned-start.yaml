# The knowledge base of Shin & Cui, "Design of a Knowledge-Based Controller for Intelligent Control
# Systems" (Section III): a decision-tree search for the augment c added to the servo's reference,
# Xr(k) = Xd(k) + c, stopped when the predicted error is within eps or after N iterations.
# The search is stated exactly in docs/design.md ("The paper's search, exactly"); the rule
# language is described in rules/README.md.
kbc: 1
name: paper
# fuzz seed: rules/paper.yaml with other defaults (learn_start 1, learn_after 2); the same fingerprint, so it runs compiled too
description: decision-tree search for the reference augment, its monitors and a learned start node (Section III)

templates:
  # Written by the controller every sample, one per axis.
  sample: {axis: 0, k: -1, desired: 0, target: 0}
  # The search node of one axis: interval [a, b], augment c, predicted error e at c; the best c seen;
  # the direction of the last step (1 up, -1 down) and how often it turned, for the timeout rule;
  # whether the node came from experience, and the predicted errors at its ends (ea at a, eb at b).
  node: {axis: 0, k: -1, a: 0, b: 0, c: 0, e: 0, target: 0, iter: 0, best_c: 0, best_e: 0, done: 1,
         asked: 0, dir: 0, turns: 0, learned: 0, ea: 0, eb: 0, back: 0}
  # What the rules learn from operation, per axis (kept across samples; --save-learned saves it):
  # the last final augment and its last change, and how well two guesses of the next one did (mean
  # squares, exponentially weighted): "the same c again" (hold) and "c plus its last change" (trend).
  experience: {axis: 0, k: -1, count: 0, last_c: 0, last_dc: 0, err_hold: 0, err_trend: 0}

parameters:
  K: {default: 0.6, range: "(0, 1)", doc: "weighting factor: the step size of the search"}
  eps: {default: 0.01, range: "(0, inf)", doc: "error tolerance: stop when |e| <= eps"}
  a0: {default: -30, doc: "lower bound of the augment"}
  b0: {default: 30, doc: "upper bound of the augment"}
  N: {default: 60, range: "[1, inf)", integer: true, doc: "iterations before the timeout rule stops the search"}
  # Bound adjustment (Section III.B): what to do when c comes within delta of a0 or b0 while |e| > eps.
  delta: {default: 0.05, range: "(0, inf)", doc: "how close to a bound counts as reaching it"}
  bound_action: {default: 3, range: "[0, 3]", integer: true, doc: "0 off, 1 widen the bound, 2 ask the operator, 3 stop with the best c"}
  widen: {default: 2, range: "(1, inf)", doc: "factor by which a bound is widened"}
  a_limit: {default: -1000, doc: "hard limit below which a0 is never widened"}
  b_limit: {default: 1000, doc: "hard limit above which b0 is never widened"}
  # Timeout with K modification (Section III.B).
  K_low: {default: 0.1, range: "(0, 1)", doc: "K never moves below this"}
  K_high: {default: 0.9, range: "(0, 1)", doc: "K never moves above this"}
  # Learned start node (Section III.C).
  learn_start: {default: 1, range: "[0, 1]", integer: true, doc: "1: start from a node learned from operation"}
  learn_after: {default: 2, range: "[2, inf)", integer: true, doc: "samples of experience before it is used"}
  learn_rate: {default: 0.2, range: "(0, 1]", doc: "weight of the newest sample in the learned error statistics"}
  learn_width: {default: 4, range: "(0, inf)", doc: "half-width of a learned node, in RMS errors of the learned guess"}
  # Against chatter (a closed loop with a zero near -1 makes an exact one-step inverse alternate).
  max_dc: {default: 0, range: "[0, inf)", doc: "if > 0, c moves at most this much from one sample to the next"}

require:
  - check: a0 < b0
    message: the lower bound a0 must be below the upper bound b0
  - check: a0 < 0 && 0 < b0
    message: the root node's augment c = 0 must lie inside (a0, b0)
  - check: a_limit <= a0 && b0 <= b_limit
    message: the hard limits must enclose the bounds
  - check: K_low <= K && K <= K_high
    message: K must start between K_low and K_high

functions:
  predict: {args: 2, doc: "predicted output X(k+d|k) of axis when its reference is Xd(k) + augment"}
  ask_operator: {args: 3, doc: "(axis, side -1 lower / 1 upper, bound): the operator's new bound"}

goals:
  start_node: {args: [node], doc: "the node the search of this sample starts from (Section III.C)"}

groups: [start, search, learn]

# How the knowledge-based controller reads and writes working memory.
controller:
  sample: sample
  answer: node
  augment: c
  iterations: iter
  error: e
  best: best_c
  learned: experience

rules:
  - name: new_sample
    group: start
    doc: a new sample starts a new search, from the node that backward chaining on start_node chooses
    match: {s: sample, n: node}
    if: [n.axis == s.axis, n.k != s.k]
    then:
      - set: {n.k: s.k, n.target: s.target, n.iter: 0, n.done: 0, n.asked: 0, n.dir: 0, n.turns: 0, n.back: 0}
      - prove: start_node(n)

  - name: start_from_experience
    concludes: start_node
    salience: 10
    doc: >-
      once learned (learn_start = 1, enough experience), start at the better of the two guesses of c, with
      a width from how well that guess has done; the predicted errors at the ends tell whether it brackets
    match: {n: node, x: experience}
    if: [learn_start == 1, x.axis == n.axis, x.count >= learn_after]
    then:
      - set:
          n.c: "clamp(x.last_c + (x.err_trend < x.err_hold ? x.last_dc : 0), a0 + delta, b0 - delta)"
          n.a: max(a0, n.c - learn_width * sqrt(min(x.err_hold, x.err_trend)) - eps)
          n.b: min(b0, n.c + learn_width * sqrt(min(x.err_hold, x.err_trend)) + eps)
          n.e: predict(n.axis, n.c) - n.target
          n.ea: predict(n.axis, n.a) - n.target
          n.eb: predict(n.axis, n.b) - n.target
          n.best_c: n.c
          n.best_e: n.e
          n.learned: 1

  - name: start_near_last_augment
    concludes: start_node
    salience: 20
    doc: >-
      with max_dc > 0 the search is confined to [last c - max_dc, last c + max_dc]: it starts at the
      last c, so the augment changes by at most max_dc per sample (a remedy for chatter)
    match: {n: node, x: experience}
    if: [max_dc > 0, x.axis == n.axis, x.count >= 1]
    then:
      - set:
          n.a: max(a0, x.last_c - max_dc)
          n.b: min(b0, x.last_c + max_dc)
          n.c: clamp(x.last_c, n.a, n.b)
          n.e: predict(n.axis, n.c) - n.target
          n.best_c: n.c
          n.best_e: n.e
          n.learned: 0

  - name: start_at_root
    concludes: start_node
    doc: the paper's plain search starts at the root node ([a0, b0], c = 0), not modifying the reference
    match: {n: node}
    then:
      - set:
          n.a: a0
          n.b: b0
          n.c: 0
          n.e: predict(n.axis, 0) - n.target
          n.best_c: 0
          n.best_e: n.e
          n.learned: 0

  - name: back_to_lower_ancestor
    group: search
    salience: 28
    doc: >-
      a learned node whose lower end still predicts too high an output does not bracket the solution:
      move backward to an ancestor with a wider interval below, until it brackets (or reaches a0)
    match: {n: node}
    if: [n.done == 0, n.learned == 1, abs(n.e) > eps, n.ea > eps, n.a > a0]
    then:
      - set:
          n.a: max(a0, n.a - 3 * (n.b - n.a))
          n.ea: predict(n.axis, n.a) - n.target
          n.back: n.back + 1

  - name: back_to_upper_ancestor
    group: search
    salience: 28
    doc: the same, above
    match: {n: node}
    if: [n.done == 0, n.learned == 1, abs(n.e) > eps, n.eb < -eps, n.b < b0]
    then:
      - set:
          n.b: min(b0, n.b + 3 * (n.b - n.a))
          n.eb: predict(n.axis, n.b) - n.target
          n.back: n.back + 1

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

  - name: widen_upper_bound
    group: search
    salience: 25
    counter: bound_hits
    doc: "c reached b0 while |e| > eps: widen b0 (up to b_limit) and go on searching"
    match: {n: node}
    if: [n.done == 0, abs(n.e) > eps, b0 - n.c < delta, n.e < 0, bound_action == 1, b0 < b_limit]
    then:
      - set: {b0: "min(b0 * widen, b_limit)", n.b: b0}

  - name: widen_lower_bound
    group: search
    salience: 25
    counter: bound_hits
    doc: "c reached a0 while |e| > eps: widen a0 (down to a_limit) and go on searching"
    match: {n: node}
    if: [n.done == 0, abs(n.e) > eps, n.c - a0 < delta, n.e > 0, bound_action == 1, a0 > a_limit]
    then:
      - set: {a0: "max(a0 * widen, a_limit)", n.a: a0}

  - name: ask_operator_upper
    group: search
    salience: 25
    counter: bound_hits
    doc: "c reached b0 while |e| > eps: ask the operator for a new upper bound (once per sample)"
    match: {n: node}
    if: [n.done == 0, abs(n.e) > eps, b0 - n.c < delta, n.e < 0, bound_action == 2, n.asked == 0]
    then:
      - set: {n.asked: 1, b0: "clamp(ask_operator(n.axis, 1, b0), b0, b_limit)", n.b: b0}

  - name: ask_operator_lower
    group: search
    salience: 25
    counter: bound_hits
    doc: "c reached a0 while |e| > eps: ask the operator for a new lower bound (once per sample)"
    match: {n: node}
    if: [n.done == 0, abs(n.e) > eps, n.c - a0 < delta, n.e > 0, bound_action == 2, n.asked == 0]
    then:
      - set: {n.asked: 1, a0: "clamp(ask_operator(n.axis, -1, a0), a_limit, a0)", n.a: a0}

  - name: stop_at_bound
    group: search
    salience: 24
    counter: bound_hits
    doc: "c reached a bound while |e| > eps and the bound stays: stop and take the best c seen"
    match: {n: node}
    if:
      - n.done == 0
      - abs(n.e) > eps
      - (b0 - n.c < delta && n.e < 0) || (n.c - a0 < delta && n.e > 0)
      - bound_action == 3 || (bound_action == 2 && n.asked == 1) || (bound_action == 1 && (b0 >= b_limit || a0 <= a_limit))
    then:
      - set: {n.c: n.best_c, n.e: n.best_e, n.done: 1}

  - name: stop_at_step_limit
    group: search
    salience: 24
    counter: step_limits
    doc: "with max_dc > 0, c reached the end of its confined interval while |e| > eps: stop with the best c"
    match: {n: node}
    if:
      - n.done == 0
      - max_dc > 0
      - abs(n.e) > eps
      - (n.b - n.c < delta && n.e < 0) || (n.c - n.a < delta && n.e > 0)
    then:
      - set: {n.c: n.best_c, n.e: n.best_e, n.done: 1}

  - name: timeout
    group: search
    salience: 20
    counter: timeouts
    doc: >-
      the search took N iterations without |e| <= eps: stop, take the best c seen, and modify K for the
      samples that follow. A search that kept turning had bracketed the root, and each turn shrinks the
      interval only to (1 - K) of itself: raise K. One that kept going one way was creeping toward a far
      root, each step covering only (1 - K) of the distance left: lower K. K moves halfway toward
      K_high or K_low, so it stays inside (0, 1).
    match: {n: node}
    if: [n.done == 0, abs(n.e) > eps, n.iter >= N]
    then:
      - set: {n.c: n.best_c, n.e: n.best_e, n.done: 1}
      - set: {K: "2 * n.turns >= n.iter ? (K + K_high) / 2 : (K + K_low) / 2"}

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
          n.turns: "n.turns + (n.dir == -1 ? 1 : 0)"
          n.dir: 1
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
          n.turns: "n.turns + (n.dir == 1 ? 1 : 0)"
          n.dir: -1
          n.e: predict(n.axis, n.c) - n.target

  - name: learn_from_sample
    group: learn
    doc: >-
      after a search, remember the final augment and its change, and how far each guess was from it:
      the experience a learned start node uses
    match: {n: node, x: experience}
    if: [x.axis == n.axis, n.done == 1, x.k != n.k]
    then:
      - set:
          x.err_hold: "x.count >= 2 ? x.err_hold + ((n.c - x.last_c) ^ 2 - x.err_hold) * max(learn_rate, 1 / (x.count - 1)) : 0"
          x.err_trend: "x.count >= 2 ? x.err_trend + ((n.c - x.last_c - x.last_dc) ^ 2 - x.err_trend) * max(learn_rate, 1 / (x.count - 1)) : 0"
          x.last_dc: "x.count >= 1 ? n.c - x.last_c : 0"
          x.last_c: n.c
          x.count: x.count + 1
          x.k: n.k
