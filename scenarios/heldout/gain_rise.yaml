# A third-order plant whose gain rises by 30 % at k = 300 (b times 1.3), on steps.
name: heldout_gain_rise
steps: 600
sample_time: 1.0
plant:
  type: arx
  a: [0.6, 0.25, 0.1]
  b: [-0.04, -0.02, -0.005]
  changes:
    - {at: 300, b: [-0.052, -0.026, -0.0065]}
servo: {type: proportional, kp: -15}
trajectory: {type: step, amplitude: 10, period: 100}
predictor: {type: self_tuning, horizon: 1}
controller:
  rules: ../../rules/paper.yaml
  parameters: {K: 0.6, eps: 0.01, a0: -30, b0: 30, N: 60}
