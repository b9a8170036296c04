# Tests: kbc's reading sticks at the value 0 (not its last one) from mid-sine (k = 200) into a rest that follows (to k = 320).
name: heldout_fresh_stuck_value_motion_into_rest
steps: 500
sample_time: 1.0
plant: {type: arx, a: [0.45181, 0.47546], b: [-0.04560, -0.00404]}
servo: {type: proportional, kp: -20.9}
trajectory:
  type: segments
  pieces:
    - {type: sine, samples: 250, amplitude: 10, period: 50, offset: 0}
    - {type: hold, samples: 150}
    - {type: move, to: 6, samples: 30}
    - {type: hold, samples: 71}
faults:
  - {kind: sensor_stuck, from: 200, to: 320, value: 0}
predictor: {type: self_tuning, horizon: 1}
controller:
  rules: ../../rules/paper.yaml
  parameters: {K: 0.6, eps: 0.01, a0: -30, b0: 30, N: 60}
