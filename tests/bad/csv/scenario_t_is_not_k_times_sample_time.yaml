# expect: 65 t_is_not_k_times_sample_time.csv:3:1: error: t = 1 where 0.5 was expected: t is k · sample_time (k = 1, sample_time 0.5)
steps: 10
plant: {type: arx, a: [0.45181, 0.47546], b: [-0.04560, -0.00404]}
servo: {type: proportional, kp: -20.9}
sample_time: 0.5
trajectory: {type: csv, path: t_is_not_k_times_sample_time.csv}
predictor: {type: self_tuning, horizon: 1}
controller:
  rules: ../support/rules.yaml
  parameters: {K: 0.6, eps: 0.01, a0: -30, b0: 30, N: 60}
