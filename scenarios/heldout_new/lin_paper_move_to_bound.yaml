# Tests: the paper's loop with narrow bounds a0 = -3, b0 = 3: a move from rest to 43, whose steady augment (0.0701 x 43 = 3.01) sits at b0, then one to -60 (steady augment -4.2, beyond a0), then back to 0.
name: heldout_new_lin_paper_move_to_bound
steps: 600
sample_time: 1.0
plant: {type: arx, a: [0.45181, 0.47546], b: [-0.04560, -0.00404]}
servo: {type: proportional, kp: -20.9}
trajectory:
  type: segments
  pieces:
    - {type: hold, samples: 40}
    - {type: move, to: 43, samples: 60}
    - {type: hold, samples: 150}
    - {type: move, to: -60, samples: 60}
    - {type: hold, samples: 150}
    - {type: move, to: 0, samples: 60}
    - {type: hold, samples: 81}
predictor: {type: self_tuning, horizon: 1}
controller:
  rules: ../../rules/paper.yaml
  parameters: {K: 0.6, eps: 0.01, a0: -3, b0: 3, N: 60}
