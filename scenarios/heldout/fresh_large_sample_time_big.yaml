# Tests: sample time 10 and large amplitudes (moves of 25, a sine of 25 around 5): augments near and beyond a0/b0.
name: heldout_fresh_large_sample_time_big
steps: 600
sample_time: 10.0
plant: {type: arx, a: [0.45181, 0.47546], b: [-0.04560, -0.00404]}
servo: {type: proportional, kp: -20.9}
trajectory:
  type: segments
  pieces:
    - {type: hold, samples: 30}
    - {type: move, to: 25, velocity: 0.5, acceleration: 0.01}
    - {type: hold, samples: 80}
    - {type: sine, samples: 300, amplitude: 25, period: 400, offset: 5}
predictor: {type: self_tuning, horizon: 1}
controller:
  rules: ../../rules/paper.yaml
  parameters: {K: 0.6, eps: 0.01, a0: -30, b0: 30, N: 60}
