# A third-order plant whose P loop settles at half the reference (closed-loop gain 0.47); the predictor
# stays second order.
name: heldout_third_order_sine
steps: 600
sample_time: 1.0
plant: {type: arx, a: [1.1, -0.2, -0.05], b: [0.05, 0.03, 0.01]}
servo: {type: proportional, kp: 1.5}
trajectory: {type: sine, amplitude: 10, period: 80}
predictor: {type: self_tuning, horizon: 1}
controller:
  rules: ../../rules/paper.yaml
  parameters: {K: 0.6, eps: 0.01, a0: -30, b0: 30, N: 60}
