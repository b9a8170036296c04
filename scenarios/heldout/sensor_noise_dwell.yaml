# Measurement noise sigma = 0.3 while the reference dwells: nothing to gain, much to lose.
name: heldout_sensor_noise_dwell
steps: 600
sample_time: 1.0
plant:
  type: arx
  a: [0.45181, 0.47546]
  b: [-0.04560, -0.00404]
servo: {type: proportional, kp: -20.9}
trajectory:
  type: segments
  initial: 5
  pieces:
    - {type: hold, samples: 300}
    - {type: hold, samples: 301, value: -5}
sensor: {noise: {std: 0.3, seed: 23}}
predictor: {type: self_tuning, horizon: 1}
controller:
  rules: ../../rules/paper.yaml
  parameters: {K: 0.6, eps: 0.01, a0: -30, b0: 30, N: 60}
