# expect: 65 :8:7: error: trajectory of axis q2: its values over the 11 samples the run reads reach 1.0000000000000002e+306
steps: 10
sample_time: 0.01
plant: {type: two_link_arm}
servo: {type: computed_torque}
trajectory:
  q1: {type: sine, amplitude: 0.5, period: 2}
  q2: {type: parabola, coefficient: 1e308}
predictor: {type: self_tuning, horizon: 1}
controller:
  rules: support/rules.yaml
  parameters: {K: 0.6, eps: 0.01, a0: -30, b0: 30, N: 60}
