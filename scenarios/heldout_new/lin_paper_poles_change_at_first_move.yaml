# Tests (own choice): the paper's loop rests 200 samples, and its plant's poles change (a = (1.2, -0.3): closed loop from 0.42, -0.92 to 0.12 +- 0.61j) at the very sample its first move starts: the model learned at rest meets a new plant in motion; moves of +10, -15, +5.
name: heldout_new_lin_paper_poles_change_at_first_move
steps: 600
sample_time: 1.0
plant:
  type: arx
  a: [0.45181, 0.47546]
  b: [-0.04560, -0.00404]
  changes: [{at: 200, a: [1.2, -0.3]}]
servo: {type: proportional, kp: -20.9}
trajectory:
  type: segments
  pieces:
    - {type: hold, samples: 200}
    - {type: move, to: 10, samples: 30}
    - {type: hold, samples: 100}
    - {type: move, to: -5, samples: 30}
    - {type: hold, samples: 100}
    - {type: move, to: 0, samples: 30}
    - {type: hold, samples: 111}
predictor: {type: self_tuning, horizon: 1}
controller:
  rules: ../../rules/paper.yaml
  parameters: {K: 0.6, eps: 0.01, a0: -30, b0: 30, N: 60}
