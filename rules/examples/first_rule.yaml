  # Your first rule (rules/README.md, "Your first rule"), to append to a copy of rules/paper.yaml, at
  # the end of its `rules:` list. A smooth trajectory asks for an augment that moves smoothly too: start
  # the search where the augment's last change points, in a narrow interval around it.
  - name: start_from_trend
    concludes: start_node
    salience: 5
    counter: trend_starts
    doc: >-
      start at the last augment plus its last change, in an interval twice that change wide on each side
      (and eps); should it not bracket the solution, the back_to_*_ancestor rules widen it
    match: {n: node, x: experience}
    if: [x.axis == n.axis, x.count >= 2]
    then:
      - set:
          n.c: clamp(x.last_c + x.last_dc, a0 + delta, b0 - delta)
          n.a: max(a0, n.c - 2 * abs(x.last_dc) - eps)
          n.b: min(b0, n.c + 2 * abs(x.last_dc) + eps)
          n.e: predict(n.axis, n.c) - n.target
          n.ea: predict(n.axis, n.a) - n.target
          n.eb: predict(n.axis, n.b) - n.target
          n.best_c: n.c
          n.best_e: n.e
          n.learned: 1
