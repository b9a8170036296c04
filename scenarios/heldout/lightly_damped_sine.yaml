# The lightly damped loop (zeta = 0.03) on a slow sine.
name: heldout_lightly_damped_sine
steps: 800
sample_time: 1.0
plant: {type: arx, a: [1.9935, -0.9322], b: [0.1, 0.05]}
servo: {type: proportional, kp: 1.0}
trajectory: {type: sine, amplitude: 5, period: 100}
predictor: {type: self_tuning, horizon: 1}
controller:
  rules: ../../rules/paper.yaml
  parameters: {K: 0.6, eps: 0.01, a0: -30, b0: 30, N: 60}
