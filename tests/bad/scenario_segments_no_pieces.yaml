# expect: 65 :5:38: error: trajectory.pieces must be a list of at least one piece {type, samples, ...}
steps: 10
plant: {type: arx, a: [0.45181, 0.47546], b: [-0.04560, -0.00404]}
servo: {type: proportional, kp: -20.9}
trajectory: {type: segments, pieces: []}
predictor: {type: self_tuning, horizon: 1}
controller:
  rules: support/rules.yaml
  parameters: {K: 0.6, eps: 0.01, a0: -30, b0: 30, N: 60}
