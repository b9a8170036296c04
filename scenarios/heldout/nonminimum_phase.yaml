# A zero outside the unit circle (z = 2) at delay 1: the loop first moves the wrong way.
name: heldout_nonminimum_phase
steps: 600
sample_time: 1.0
plant: {type: arx, a: [0.45181, 0.47546], b: [0.03, -0.06]}
servo: {type: proportional, kp: -8}
trajectory: {type: sine, amplitude: 10, period: 50}
predictor: {type: self_tuning, horizon: 1}
controller:
  rules: ../../rules/paper.yaml
  parameters: {K: 0.6, eps: 0.01, a0: -30, b0: 30, N: 60}
