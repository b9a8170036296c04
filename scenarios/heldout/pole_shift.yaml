# The plant's poles move at k = 250 (a1, a2 = 0.35, 0.45: the loop's pole at z = -0.92 moves to -0.98 and
# its gain drops from 0.93 to 0.84), on point-to-point moves.
name: heldout_pole_shift
steps: 600
sample_time: 1.0
plant:
  type: arx
  a: [0.45181, 0.47546]
  b: [-0.04560, -0.00404]
  changes:
    - {at: 250, a: [0.35, 0.45]}
servo: {type: proportional, kp: -20.9}
trajectory:
  type: segments
  pieces:
    - {type: hold, samples: 20}
    - {type: move, to: 10, samples: 60}
    - {type: hold, samples: 90}
    - {type: move, to: -10, samples: 60}
    - {type: hold, samples: 90}
    - {type: move, to: 10, samples: 60}
    - {type: hold, samples: 90}
    - {type: move, to: 0, samples: 60}
    - {type: hold, samples: 71}
predictor: {type: self_tuning, horizon: 1}
controller:
  rules: ../../rules/paper.yaml
  parameters: {K: 0.6, eps: 0.01, a0: -30, b0: 30, N: 60}
