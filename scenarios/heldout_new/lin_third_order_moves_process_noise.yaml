# Tests: a third-order plant (open-loop poles 0.5, 0.45 +- 0.31j; closed loop with kp = 3 at |z| <= 0.715, gain 0.375), process noise sigma 0.05, moves from rest of 5, -13 and +10, the predictor told the orders (3, 3).
name: heldout_new_lin_third_order_moves_process_noise
steps: 600
sample_time: 1.0
plant:
  type: arx
  a: [1.4, -0.75, 0.15]
  b: [0.02, 0.015, 0.005]
  noise: {std: 0.05, seed: 5}
servo: {type: proportional, kp: 3}
trajectory:
  type: segments
  pieces:
    - {type: hold, samples: 50}
    - {type: move, to: 5, samples: 40}
    - {type: hold, samples: 100}
    - {type: move, to: -8, samples: 20}
    - {type: hold, samples: 100}
    - {type: move, to: 2, samples: 80}
    - {type: hold, samples: 211}
predictor: {type: self_tuning, horizon: 1, output_order: 3, input_order: 3}
controller:
  rules: ../../rules/paper.yaml
  parameters: {K: 0.6, eps: 0.01, a0: -30, b0: 30, N: 60}
