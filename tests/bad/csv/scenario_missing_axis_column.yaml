# expect: 65 missing_axis_column.csv:1:1: error: trajectory header has no column for axis 'q2'
steps: 10
sample_time: 0.01
plant: {type: two_link_arm}
servo: {type: computed_torque}
trajectory: {type: csv, path: missing_axis_column.csv}
predictor: {type: self_tuning, horizon: 1}
controller:
  rules: ../support/rules.yaml
  parameters: {K: 0.6, eps: 0.01, a0: -30, b0: 30, N: 60}
