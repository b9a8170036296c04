# A chirp that ends near the Nyquist frequency (0.02 to 0.45 cycles per sample).
name: heldout_chirp_fast
steps: 800
sample_time: 1.0
plant: {type: arx, a: [0.45181, 0.47546], b: [-0.04560, -0.00404]}
servo: {type: proportional, kp: -20.9}
trajectory:
  type: segments
  pieces:
    - {type: chirp, samples: 801, amplitude: 5, f0: 0.02, f1: 0.45}
predictor: {type: self_tuning, horizon: 1}
controller:
  rules: ../../rules/paper.yaml
  parameters: {K: 0.6, eps: 0.01, a0: -30, b0: 30, N: 60}
