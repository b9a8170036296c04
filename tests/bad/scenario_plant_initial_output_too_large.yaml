# expect: 65 :3:8: error: plant: the servo alone (Xr = Xd) gives X = 1e+200 on axis y at k = 0
steps: 10
plant: {type: arx, a: [0.45181, 0.47546], b: [-0.04560, -0.00404], initial_output: 1e200}
servo: {type: proportional, kp: -20.9}
trajectory: {type: sine, amplitude: 20, period: 60}
predictor: {type: self_tuning, horizon: 1}
controller:
  rules: support/rules.yaml
  parameters: {K: 0.6, eps: 0.01, a0: -30, b0: 30, N: 60}
