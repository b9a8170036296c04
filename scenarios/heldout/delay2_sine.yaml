# The paper's plant with one more sample of input delay (b1 = 0): the predictor looks two samples ahead
# with delay 2.
name: heldout_delay2_sine
steps: 600
sample_time: 1.0
plant: {type: arx, a: [0.45181, 0.47546], b: [0, -0.04560, -0.00404]}
servo: {type: proportional, kp: -20.9}
trajectory: {type: sine, amplitude: 20, period: 60}
predictor: {type: self_tuning, horizon: 2, delay: 2, input_order: 3}
controller:
  rules: ../../rules/paper.yaml
  parameters: {K: 0.6, eps: 0.01, a0: -30, b0: 30, N: 60}
