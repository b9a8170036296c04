# Tests: input delay 2 with the predictor told (horizon 2, delay 2) on point-to-point moves and a softer servo (kp = -12).
name: heldout_fresh_delay2_told_moves
steps: 600
sample_time: 1.0
plant: {type: arx, a: [0.45181, 0.47546], b: [0, -0.04560, -0.00404]}
servo: {type: proportional, kp: -12}
trajectory:
  type: segments
  pieces:
    - {type: hold, samples: 40}
    - {type: move, to: 10, samples: 40}
    - {type: hold, samples: 100}
    - {type: move, to: -10, samples: 60}
    - {type: hold, samples: 100}
    - {type: move, to: 0, samples: 30}
    - {type: hold, samples: 231}
predictor: {type: self_tuning, horizon: 2, delay: 2, input_order: 3}
controller:
  rules: ../../rules/paper.yaml
  parameters: {K: 0.6, eps: 0.01, a0: -30, b0: 30, N: 60}
