# Tests: process noise sigma = 0.3 through a 250-sample dwell (only noise to learn from), then point-to-point moves.
name: heldout_fresh_process_noise_dwell_then_ptp
steps: 700
sample_time: 1.0
plant:
  type: arx
  a: [0.45181, 0.47546]
  b: [-0.04560, -0.00404]
  noise: {std: 0.3, seed: 31}
servo: {type: proportional, kp: -20.9}
trajectory:
  type: segments
  pieces:
    - {type: hold, samples: 250, value: 0}
    - {type: move, to: 12, samples: 40}
    - {type: hold, samples: 80}
    - {type: move, to: -6, samples: 25}
    - {type: hold, samples: 80}
    - {type: move, to: 4, samples: 60}
    - {type: hold, samples: 166}
predictor: {type: self_tuning, horizon: 1}
controller:
  rules: ../../rules/paper.yaml
  parameters: {K: 0.6, eps: 0.01, a0: -30, b0: 30, N: 60}
