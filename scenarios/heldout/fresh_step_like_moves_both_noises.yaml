# Tests: near-step moves (2 samples each) of changing size, process noise 0.05 and measurement noise 0.2, poles shifted at k = 350.
name: heldout_fresh_step_like_moves_both_noises
steps: 700
sample_time: 1.0
plant:
  type: arx
  a: [0.45181, 0.47546]
  b: [-0.04560, -0.00404]
  noise: {std: 0.05, seed: 61}
  changes:
    - {at: 350, a: [0.6, 0.3], b: [-0.04560, -0.00404]}
servo: {type: proportional, kp: -20.9}
sensor: {noise: {std: 0.2, seed: 67}}
trajectory:
  type: segments
  pieces:
    - {type: hold, samples: 60}
    - {type: move, to: 4, samples: 2}
    - {type: hold, samples: 70}
    - {type: move, to: -12, samples: 2}
    - {type: hold, samples: 70}
    - {type: move, to: 1, samples: 2}
    - {type: hold, samples: 150}
    - {type: move, to: 9, samples: 2}
    - {type: hold, samples: 70}
    - {type: move, to: -3, samples: 2}
    - {type: hold, samples: 271}
predictor: {type: self_tuning, horizon: 1}
controller:
  rules: ../../rules/paper.yaml
  parameters: {K: 0.6, eps: 0.01, a0: -30, b0: 30, N: 60}
