# Tests: a fourth-order plant (open-loop poles within |z| = 0.937; closed loop with kp = -6 at |z| <= 0.803,
# a complex pair 0.525 +- 0.608j), the predictor left at its default orders, on moves and a sine.
name: heldout_fresh_fourth_order
steps: 700
sample_time: 1.0
plant: {type: arx, a: [1.2, -0.2, -0.15, 0.1], b: [-0.05, -0.03, -0.01, -0.005]}
servo: {type: proportional, kp: -6}
trajectory:
  type: segments
  pieces:
    - {type: hold, samples: 30}
    - {type: move, to: 10, samples: 40}
    - {type: hold, samples: 100}
    - {type: move, to: -10, samples: 60}
    - {type: hold, samples: 100}
    - {type: sine, samples: 300, amplitude: 8, period: 40}
predictor: {type: self_tuning, horizon: 1}
controller:
  rules: ../../rules/paper.yaml
  parameters: {K: 0.6, eps: 0.01, a0: -30, b0: 30, N: 60}
