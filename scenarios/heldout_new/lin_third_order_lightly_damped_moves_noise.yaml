# Tests: a third-order plant (open-loop poles 0.7, 0.75 +- 0.3j, zeros at |z| = 0.26; closed loop with kp = 1 at 0.56 and 0.80 +- 0.40j (|z| = 0.899), gain 0.48), sensor noise sigma 0.1, moves from rest of +4, -10, +16 in 25, 60, 15 samples; the predictor left at its default (second) order.
name: heldout_new_lin_third_order_lightly_damped_moves_noise
steps: 620
sample_time: 1.0
plant: {type: arx, a: [2.2, -1.7025, 0.45675], b: [0.03, 0.01, 0.002]}
servo: {type: proportional, kp: 1}
trajectory:
  type: segments
  pieces:
    - {type: hold, samples: 60}
    - {type: move, to: 4, samples: 25}
    - {type: hold, samples: 150}
    - {type: move, to: -6, samples: 60}
    - {type: hold, samples: 150}
    - {type: move, to: 10, samples: 15}
    - {type: hold, samples: 161}
sensor: {noise: {std: 0.1, seed: 53}}
predictor: {type: self_tuning, horizon: 1}
controller:
  rules: ../../rules/paper.yaml
  parameters: {K: 0.6, eps: 0.01, a0: -30, b0: 30, N: 60}
