# Tests: kbc's reading sticks during a rest (k = 120) and frees only mid-move (k = 175), the move starting at k = 150.
name: heldout_fresh_stuck_rest_into_motion
steps: 500
sample_time: 1.0
plant: {type: arx, a: [0.45181, 0.47546], b: [-0.04560, -0.00404]}
servo: {type: proportional, kp: -20.9}
trajectory:
  type: segments
  pieces:
    - {type: move, to: 5, samples: 30}
    - {type: hold, samples: 120}
    - {type: move, to: -12, samples: 50}
    - {type: hold, samples: 100}
    - {type: move, to: 3, samples: 40}
    - {type: hold, samples: 160}
faults:
  - {kind: sensor_stuck, from: 120, to: 175}
predictor: {type: self_tuning, horizon: 1}
controller:
  rules: ../../rules/paper.yaml
  parameters: {K: 0.6, eps: 0.01, a0: -30, b0: 30, N: 60}
