# expect: 65 extra_column.csv:1:1: error: trajectory header names 2 axes; the subsystem has 1
steps: 10
plant: {type: arx, a: [0.45181, 0.47546], b: [-0.04560, -0.00404]}
servo: {type: proportional, kp: -20.9}
trajectory: {type: csv, path: extra_column.csv}
predictor: {type: self_tuning, horizon: 1}
controller:
  rules: ../support/rules.yaml
  parameters: {K: 0.6, eps: 0.01, a0: -30, b0: 30, N: 60}
