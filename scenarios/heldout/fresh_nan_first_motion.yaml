# Tests: a NaN burst (k = 50..57) exactly where the first motion after a 50-sample rest begins.
name: heldout_fresh_nan_first_motion
steps: 400
sample_time: 1.0
plant: {type: arx, a: [0.45181, 0.47546], b: [-0.04560, -0.00404]}
servo: {type: proportional, kp: -20.9}
trajectory:
  type: segments
  pieces:
    - {type: hold, samples: 50}
    - {type: move, to: 10, samples: 30}
    - {type: hold, samples: 100}
    - {type: move, to: -5, samples: 30}
    - {type: hold, samples: 191}
faults:
  - {kind: measurement_nan, from: 50, to: 57}
predictor: {type: self_tuning, horizon: 1}
controller:
  rules: ../../rules/paper.yaml
  parameters: {K: 0.6, eps: 0.01, a0: -30, b0: 30, N: 60}
