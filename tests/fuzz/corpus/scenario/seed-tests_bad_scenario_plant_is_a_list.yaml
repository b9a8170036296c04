# expect: 65 :3:8: error: plant must be a map
steps: 10
plant: [arx, 0.45181, 0.47546]
servo: {type: proportional, kp: -20.9}
trajectory: {type: sine, amplitude: 20, period: 60}
predictor: {type: self_tuning, horizon: 1}
controller:
  rules: support/rules.yaml
  parameters: {K: 0.6, eps: 0.01, a0: -30, b0: 30, N: 60}
