# paper_linear_noise with a wrong prior: the reference's gain of the wrong sign (beta = -kp b). The trust
# rules must find it wrong and relearn the loop before it makes the run worse than the servo alone.
name: heldout_linear_noise_wrong_prior
steps: 2000
sample_time: 1.0
plant:
  type: arx
  a: [0.45181, 0.47546]
  b: [-0.04560, -0.00404]
  noise: {std: 0.1, seed: 7}
servo: {type: proportional, kp: -20.9}
trajectory: {type: sine, amplitude: 20, period: 60}
predictor: {type: self_tuning, horizon: 1, prior: [-0.50123, 0.391024, -0.95304, -0.084436]}
controller:
  rules: ../../rules/paper.yaml
  parameters: {K: 0.6, eps: 0.01, a0: -30, b0: 30, N: 60}
