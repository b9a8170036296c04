# Input delay 3 (b1 = b2 = 0), a softer servo (kp = -10); horizon 3, delay 3.
name: heldout_delay3_steps
steps: 600
sample_time: 1.0
plant: {type: arx, a: [0.45181, 0.47546], b: [0, 0, -0.04560, -0.00404]}
servo: {type: proportional, kp: -10}
trajectory: {type: step, amplitude: 10, period: 100}
predictor: {type: self_tuning, horizon: 3, delay: 3, input_order: 4}
controller:
  rules: ../../rules/paper.yaml
  parameters: {K: 0.6, eps: 0.01, a0: -30, b0: 30, N: 60}
