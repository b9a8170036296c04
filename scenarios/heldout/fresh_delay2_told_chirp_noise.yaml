# Tests: input delay 2 told to the predictor, a chirp (0.01 to 0.2 cycles/sample) after a rest, measurement noise sigma = 0.1.
name: heldout_fresh_delay2_told_chirp_noise
steps: 700
sample_time: 1.0
plant: {type: arx, a: [0.45181, 0.47546], b: [0, -0.04560, -0.00404]}
servo: {type: proportional, kp: -12}
trajectory:
  type: segments
  pieces:
    - {type: hold, samples: 100}
    - {type: chirp, samples: 601, amplitude: 8, f0: 0.01, f1: 0.2}
sensor: {noise: {std: 0.1, seed: 53}}
predictor: {type: self_tuning, horizon: 2, delay: 2, input_order: 3}
controller:
  rules: ../../rules/paper.yaml
  parameters: {K: 0.6, eps: 0.01, a0: -30, b0: 30, N: 60}
