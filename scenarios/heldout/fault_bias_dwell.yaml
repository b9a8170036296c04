# The reference moves to 10 and dwells; kbc's measurement is biased by -1 for 200 samples.
name: heldout_fault_bias_dwell
steps: 600
sample_time: 1.0
plant: {type: arx, a: [0.45181, 0.47546], b: [-0.04560, -0.00404]}
servo: {type: proportional, kp: -20.9}
trajectory:
  type: segments
  pieces:
    - {type: move, to: 10, samples: 40}
    - {type: hold, samples: 561}
faults:
  - {kind: sensor_bias, from: 150, to: 350, value: -1}
predictor: {type: self_tuning, horizon: 1}
controller:
  rules: ../../rules/paper.yaml
  parameters: {K: 0.6, eps: 0.01, a0: -30, b0: 30, N: 60}
