# kbc's measurement sticks at its last value for 30 samples (the servo's own sensor is fine).
name: heldout_fault_stuck
steps: 600
sample_time: 1.0
plant: {type: arx, a: [0.45181, 0.47546], b: [-0.04560, -0.00404]}
servo: {type: proportional, kp: -20.9}
trajectory: {type: sine, amplitude: 20, period: 60}
faults:
  - {kind: sensor_stuck, from: 200, to: 230}
  - {kind: sensor_stuck, from: 400, to: 405}
predictor: {type: self_tuning, horizon: 1}
controller:
  rules: ../../rules/paper.yaml
  parameters: {K: 0.6, eps: 0.01, a0: -30, b0: 30, N: 60}
