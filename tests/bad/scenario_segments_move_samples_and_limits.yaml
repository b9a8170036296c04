# expect: 65 :8:7: error: trajectory.pieces[0]: a move takes either its 'samples' or its 'velocity' and
steps: 10
plant: {type: arx, a: [0.45181, 0.47546], b: [-0.04560, -0.00404]}
servo: {type: proportional, kp: -20.9}
trajectory:
  type: segments
  pieces:
    - {type: move, to: 1, samples: 10, velocity: 1, acceleration: 1}
predictor: {type: self_tuning, horizon: 1}
controller:
  rules: support/rules.yaml
  parameters: {K: 0.6, eps: 0.01, a0: -30, b0: 30, N: 60}
