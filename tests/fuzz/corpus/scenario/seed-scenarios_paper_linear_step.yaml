# The paper's linear example tracking a square-wave step: +10 for 50 samples, -10 for 50.
name: paper_linear_step
steps: 400
sample_time: 1.0
plant: {type: arx, a: [0.45181, 0.47546], b: [-0.04560, -0.00404]}
servo: {type: proportional, kp: -20.9}
trajectory: {type: step, amplitude: 10, period: 100}
predictor: {type: self_tuning, horizon: 1}
controller:
  rules: ../rules/paper.yaml
  parameters: {K: 0.6, eps: 0.01, a0: -30, b0: 30, N: 60}
