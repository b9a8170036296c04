# Tests: sample time 0.05 and a tiny amplitude (0.002): moves given by velocity and acceleration per unit time, then a sine.
name: heldout_fresh_small_sample_time_tiny
steps: 800
sample_time: 0.05
plant: {type: arx, a: [0.45181, 0.47546], b: [-0.04560, -0.00404]}
servo: {type: proportional, kp: -20.9}
trajectory:
  type: segments
  pieces:
    - {type: hold, samples: 40}
    - {type: move, to: 0.002, velocity: 0.001, acceleration: 0.001}
    - {type: hold, samples: 100}
    - {type: move, to: -0.001, velocity: 0.002, acceleration: 0.002}
    - {type: hold, samples: 100}
    - {type: sine, samples: 300, amplitude: 0.001, period: 4}
predictor: {type: self_tuning, horizon: 1}
controller:
  rules: ../../rules/paper.yaml
  parameters: {K: 0.6, eps: 0.01, a0: -30, b0: 30, N: 60}
