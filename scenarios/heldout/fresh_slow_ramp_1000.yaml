# Tests: a slow ramp of 1000 samples (0 to 20, 0.02 per sample), then a hold: a near-constant regressor for long.
name: heldout_fresh_slow_ramp_1000
steps: 1200
sample_time: 1.0
plant: {type: arx, a: [0.45181, 0.47546], b: [-0.04560, -0.00404]}
servo: {type: proportional, kp: -20.9}
trajectory:
  type: segments
  pieces:
    - {type: hold, samples: 20}
    - {type: ramp, to: 20, samples: 1000}
    - {type: hold, samples: 181}
predictor: {type: self_tuning, horizon: 1}
controller:
  rules: ../../rules/paper.yaml
  parameters: {K: 0.6, eps: 0.01, a0: -30, b0: 30, N: 60}
