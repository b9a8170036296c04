# expect: 65 :6:55: error: predictor.bias_gate
steps: 10
plant: {type: arx, a: [0.45181, 0.47546], b: [-0.04560, -0.00404]}
servo: {type: proportional, kp: -20.9}
trajectory: {type: sine, amplitude: 20, period: 60}
predictor: {type: self_tuning, horizon: 1, bias_gate: maybe}
controller:
  rules: support/rules.yaml
  parameters: {K: 0.6, eps: 0.01, a0: -30, b0: 30, N: 60}
