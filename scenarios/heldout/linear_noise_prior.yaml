# The sine scenario with Gaussian noise in the plant equation (sigma = 0.1, paper_linear_noise) with the nominal
# prior: no warm-up to pay, so the whole run's MS stays near sigma^2 (no causal controller can beat it).
name: heldout_linear_noise_prior
steps: 2000
sample_time: 1.0
plant:
  type: arx
  a: [0.45181, 0.47546]
  b: [-0.04560, -0.00404]
  noise: {std: 0.1, seed: 7}
servo: {type: proportional, kp: -20.9}
trajectory: {type: sine, amplitude: 20, period: 60}
predictor: {type: self_tuning, horizon: 1, prior: nominal}
controller:
  rules: ../../rules/paper.yaml
  parameters: {K: 0.6, eps: 0.01, a0: -30, b0: 30, N: 60}
