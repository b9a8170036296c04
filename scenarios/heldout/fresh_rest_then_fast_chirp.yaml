# Tests: 300 samples of rest (the model learns nothing), then at once a fast chirp (0.1 to 0.4 cycles/sample).
name: heldout_fresh_rest_then_fast_chirp
steps: 800
sample_time: 1.0
plant: {type: arx, a: [0.45181, 0.47546], b: [-0.04560, -0.00404]}
servo: {type: proportional, kp: -20.9}
trajectory:
  type: segments
  initial: 2
  pieces:
    - {type: hold, samples: 300}
    - {type: chirp, samples: 500, amplitude: 6, f0: 0.1, f1: 0.4}
predictor: {type: self_tuning, horizon: 1}
controller:
  rules: ../../rules/paper.yaml
  parameters: {K: 0.6, eps: 0.01, a0: -30, b0: 30, N: 60}
