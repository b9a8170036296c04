# The paper's linear example tracking a parabola: Xd = 0.0005 t^2 (80 at t = 400).
name: paper_linear_parabola
steps: 400
sample_time: 1.0
plant: {type: arx, a: [0.45181, 0.47546], b: [-0.04560, -0.00404]}
servo: {type: proportional, kp: -20.9}
trajectory: {type: parabola, coefficient: 0.0005}
predictor: {type: self_tuning, horizon: 1}
controller:
  rules: ../rules/paper.yaml
  parameters: {K: 0.6, eps: 0.01, a0: -30, b0: 30, N: 60}
