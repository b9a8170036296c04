# expect: 65 :9:29: error: parameter eps must be a number, got '1e-400', which is too small to represent
steps: 10
plant: {type: arx, a: [0.45181, 0.47546], b: [-0.04560, -0.00404]}
servo: {type: proportional, kp: -20.9}
trajectory: {type: sine, amplitude: 20, period: 60}
predictor: {type: self_tuning, horizon: 1}
controller:
  rules: support/rules.yaml
  parameters: {K: 0.6, eps: 1e-400, a0: -30, b0: 30, N: 60}
