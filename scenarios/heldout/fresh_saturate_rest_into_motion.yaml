# Tests: kbc's reading saturates at 6 from a rest at 5 (k = 60) through a move to 12 (k = 100..140) until k = 200.
name: heldout_fresh_saturate_rest_into_motion
steps: 400
sample_time: 1.0
plant: {type: arx, a: [0.45181, 0.47546], b: [-0.04560, -0.00404]}
servo: {type: proportional, kp: -20.9}
trajectory:
  type: segments
  pieces:
    - {type: move, to: 5, samples: 30}
    - {type: hold, samples: 70}
    - {type: move, to: 12, samples: 40}
    - {type: hold, samples: 100}
    - {type: move, to: 0, samples: 40}
    - {type: hold, samples: 121}
faults:
  - {kind: sensor_saturate, from: 60, to: 200, low: -100, high: 6}
predictor: {type: self_tuning, horizon: 1}
controller:
  rules: ../../rules/paper.yaml
  parameters: {K: 0.6, eps: 0.01, a0: -30, b0: 30, N: 60}
