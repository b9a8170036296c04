# Input delay 3 (kp = -10) with the default predictor (horizon 1, delay 1).
name: heldout_delay3_untold
steps: 600
sample_time: 1.0
plant: {type: arx, a: [0.45181, 0.47546], b: [0, 0, -0.04560, -0.00404]}
servo: {type: proportional, kp: -10}
trajectory: {type: sine, amplitude: 10, period: 80}
predictor: {type: self_tuning, horizon: 1}
controller:
  rules: ../../rules/paper.yaml
  parameters: {K: 0.6, eps: 0.01, a0: -30, b0: 30, N: 60}
