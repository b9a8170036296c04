# A chirp from 0.005 to 0.2 cycles per sample over 800 samples.
name: heldout_chirp
steps: 800
sample_time: 1.0
plant: {type: arx, a: [0.45181, 0.47546], b: [-0.04560, -0.00404]}
servo: {type: proportional, kp: -20.9}
trajectory:
  type: segments
  pieces:
    - {type: chirp, samples: 801, amplitude: 10, f0: 0.005, f1: 0.2}
predictor: {type: self_tuning, horizon: 1}
controller:
  rules: ../../rules/paper.yaml
  parameters: {K: 0.6, eps: 0.01, a0: -30, b0: 30, N: 60}
