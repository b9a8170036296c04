# Bursts of NaN measurements, with measurement noise sigma = 0.05.
name: heldout_fault_nan_bursts
steps: 800
sample_time: 1.0
plant: {type: arx, a: [0.45181, 0.47546], b: [-0.04560, -0.00404]}
servo: {type: proportional, kp: -20.9}
trajectory: {type: sine, amplitude: 20, period: 60}
sensor: {noise: {std: 0.05, seed: 5}}
faults:
  - {kind: measurement_nan, from: 100, to: 103}
  - {kind: measurement_nan, from: 250, to: 260}
  - {kind: measurement_nan, from: 400, to: 401}
  - {kind: measurement_nan, from: 402, to: 403}
  - {kind: measurement_nan, from: 600, to: 630}
predictor: {type: self_tuning, horizon: 1}
controller:
  rules: ../../rules/paper.yaml
  parameters: {K: 0.6, eps: 0.01, a0: -30, b0: 30, N: 60}
