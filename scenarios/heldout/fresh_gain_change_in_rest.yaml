# Tests: the plant's gain halves (b x 0.5; closed-loop poles 0.646, -0.671 after) at k = 250, in the middle of a 150-sample rest; moves before and after.
name: heldout_fresh_gain_change_in_rest
steps: 600
sample_time: 1.0
plant:
  type: arx
  a: [0.45181, 0.47546]
  b: [-0.04560, -0.00404]
  changes:
    - {at: 250, b: [-0.0228, -0.00202]}
servo: {type: proportional, kp: -20.9}
trajectory:
  type: segments
  pieces:
    - {type: hold, samples: 30}
    - {type: move, to: 10, samples: 40}
    - {type: hold, samples: 60}
    - {type: move, to: -10, samples: 40}
    - {type: hold, samples: 150}
    - {type: move, to: 10, samples: 40}
    - {type: hold, samples: 60}
    - {type: move, to: 0, samples: 40}
    - {type: hold, samples: 141}
predictor: {type: self_tuning, horizon: 1}
controller:
  rules: ../../rules/paper.yaml
  parameters: {K: 0.6, eps: 0.01, a0: -30, b0: 30, N: 60}
