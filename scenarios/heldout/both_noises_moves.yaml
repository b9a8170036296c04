# Process and measurement noise (sigma = 0.1 each) on point-to-point moves.
name: heldout_both_noises_moves
steps: 800
sample_time: 1.0
plant:
  type: arx
  a: [0.45181, 0.47546]
  b: [-0.04560, -0.00404]
  noise: {std: 0.1, seed: 11}
servo: {type: proportional, kp: -20.9}
trajectory:
  type: segments
  pieces:
    - {type: hold, samples: 40}
    - {type: move, to: 15, samples: 50}
    - {type: hold, samples: 150}
    - {type: move, to: -15, samples: 80}
    - {type: hold, samples: 150}
    - {type: move, to: 0, samples: 50}
    - {type: hold, samples: 281}
sensor: {noise: {std: 0.1, seed: 23}}
predictor: {type: self_tuning, horizon: 1}
controller:
  rules: ../../rules/paper.yaml
  parameters: {K: 0.6, eps: 0.01, a0: -30, b0: 30, N: 60}
