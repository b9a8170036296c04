# The timeout rule's K modification at work: K = 0.97 creeps toward the root by 3 % of the distance
# per step, so the first searches time out after N = 12 iterations; the timeout rule moves K toward
# K_low or K_high for the samples that follow, and later searches converge in fewer iterations.
name: paper_linear_slow_K
steps: 400
sample_time: 1.0
plant: {type: arx, a: [0.45181, 0.47546], b: [-0.04560, -0.00404]}
servo: {type: proportional, kp: -20.9}
trajectory: {type: sine, amplitude: 20, period: 60}
predictor: {type: self_tuning, horizon: 1}
controller:
  rules: ../rules/paper.yaml
  parameters: {K: 0.97, K_high: 0.98, eps: 0.01, a0: -30, b0: 30, N: 12}
