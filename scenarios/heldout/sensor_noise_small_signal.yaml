# Measurement noise sigma = 0.5 on a slow sine of amplitude 1: the noise is half the signal.
name: heldout_sensor_noise_small_signal
steps: 1000
sample_time: 1.0
plant:
  type: arx
  a: [0.45181, 0.47546]
  b: [-0.04560, -0.00404]
servo: {type: proportional, kp: -20.9}
trajectory: {type: sine, amplitude: 1, period: 100}
sensor: {noise: {std: 0.5, seed: 23}}
predictor: {type: self_tuning, horizon: 1}
controller:
  rules: ../../rules/paper.yaml
  parameters: {K: 0.6, eps: 0.01, a0: -30, b0: 30, N: 60}
