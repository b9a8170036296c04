# A second third-order plant (fast, well damped loop) on point-to-point moves.
name: heldout_third_order_moves
steps: 600
sample_time: 1.0
plant: {type: arx, a: [0.6, 0.25, 0.1], b: [-0.04, -0.02, -0.005]}
servo: {type: proportional, kp: -15}
trajectory:
  type: segments
  pieces:
    - {type: hold, samples: 20}
    - {type: move, to: 10, samples: 50}
    - {type: hold, samples: 100}
    - {type: move, to: -10, samples: 80}
    - {type: hold, samples: 100}
    - {type: move, to: 0, samples: 50}
    - {type: hold, samples: 201}
predictor: {type: self_tuning, horizon: 1}
controller:
  rules: ../../rules/paper.yaml
  parameters: {K: 0.6, eps: 0.01, a0: -30, b0: 30, N: 60}
