# expect: 65 :9:18: error: controller.direct_groups must be true or false, got 'true' tagged '!!bool' (remove the tag)
steps: 10
plant: {type: arx, a: [0.45181, 0.47546], b: [-0.04560, -0.00404]}
servo: {type: proportional, kp: -20.9}
trajectory: {type: sine, amplitude: 20, period: 60}
predictor: {type: self_tuning, horizon: 1}
controller:
  rules: support/rules.yaml
  direct_groups: !!bool true
  parameters: {K: 0.6, eps: 0.01, a0: -30, b0: 30, N: 60}
