# expect: 65 :10:65: error: predictor.prior: unknown axis 'q3'
name: bad
steps: 10
sample_time: 0.01
plant: {type: two_link_arm}
servo: {type: computed_torque}
trajectory:
  q1: {type: sine, amplitude: 0.5, period: 1}
  q2: {type: sine, amplitude: 0.5, period: 1}
predictor: {type: self_tuning, horizon: 2, prior: {q1: nominal, q3: nominal}}
controller:
  rules: support/rules.yaml
  parameters: {K: 0.6, eps: 0.0001, a0: -1, b0: 1, N: 60}
