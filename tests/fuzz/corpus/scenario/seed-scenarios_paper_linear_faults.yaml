# Faults inside the loop, injected on purpose: a NaN measurement, an absurd measurement spike and a
# predictor that returns NaN. Each is detected; the controller passes Xd through (the servo as it
# was) while it lasts and resumes once the predictor is trusted again. See the summary's faults.
name: paper_linear_faults
steps: 400
sample_time: 1.0
plant: {type: arx, a: [0.45181, 0.47546], b: [-0.04560, -0.00404]}
servo: {type: proportional, kp: -20.9}
trajectory: {type: sine, amplitude: 20, period: 60}
predictor: {type: self_tuning, horizon: 1}
controller:
  rules: ../rules/paper.yaml
  parameters: {K: 0.6, eps: 0.01, a0: -30, b0: 30, N: 60}
  output_range: [-1000, 1000]
faults:
  - {kind: measurement_nan, from: 100, to: 105}
  - {kind: measurement_spike, from: 180, to: 182, value: 1e6}
  - {kind: predictor_nan, from: 260, to: 265}
