# FAILS the held-out gate (x0.978; oracle x1.04). Diagnosis (trace.csv): at the flip (k = 300) the model of
# gain +0.3 stays trusted on every 4th sample (refused outliers and history refills between) and pushes the reference the wrong
# way (augments +7.6, +12.4, +15.4 at k = 304, 308, 312): SE 4493 against the servo's 2415 over k = 300..324.
# The model relearns gain -0.30 by k = 325, but the search assumes a positive gain (turn_search is 0 by
# default), ends at a bound (318 bound hits) and applies augment 0: from there kbc equals the servo alone.
# With --set controller.parameters.turn_search=1 the case gives x3.82.
# Tests: the plant's input gain changes sign at k = 300 (b -> -b); the loop stays stable (closed-loop poles
# 0.374, -0.374 before; 0.892, -0.292 after) but its DC gain goes from +0.42 to -2.57.
name: heldout_fresh_sign_flip
steps: 700
sample_time: 1.0
plant:
  type: arx
  a: [0.3, 0.2]
  b: [-0.1, -0.02]
  changes:
    - {at: 300, b: [0.1, 0.02]}
servo: {type: proportional, kp: -3}
trajectory: {type: sine, amplitude: 5, period: 50}
predictor: {type: self_tuning, horizon: 1}
controller:
  rules: ../../../rules/paper.yaml
  parameters: {K: 0.6, eps: 0.01, a0: -30, b0: 30, N: 60}
