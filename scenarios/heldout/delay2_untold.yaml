# Input delay 2 with the default predictor (horizon 1, delay 1): the reference chosen now cannot reach
# the next output; kbc must at least not make it worse.
name: heldout_delay2_untold
steps: 600
sample_time: 1.0
plant: {type: arx, a: [0.45181, 0.47546], b: [0, -0.04560, -0.00404]}
servo: {type: proportional, kp: -20.9}
trajectory: {type: sine, amplitude: 20, period: 60}
predictor: {type: self_tuning, horizon: 1}
controller:
  rules: ../../rules/paper.yaml
  parameters: {K: 0.6, eps: 0.01, a0: -30, b0: 30, N: 60}
