# Tests: the arm, accurate servo: q1 makes small fast moves from rest (0.05 rad in 15 samples, 0.1 in 20, 0.15 in 15, 0.1 in 25) while q2 holds at 0.
name: heldout_new_arm_accurate_q1_small_fast_moves
steps: 400
sample_time: 0.01
plant:
  type: two_link_arm
  links:
    - {length: 1.0, com: 0.5, mass: 20, inertia: 0.8}
    - {length: 1.0, com: 0.5, mass: 10, inertia: 0.2}
  gravity: 9.81
servo:
  type: computed_torque
  kp: 986.96
  kd: 62.83
  model:
    links:
      - {length: 1.0, com: 0.5, mass: 20, inertia: 0.8}
      - {length: 1.0, com: 0.5, mass: 10, inertia: 0.2}
    gravity: 9.81
trajectory:
  q1:
    type: segments
    pieces:
    - {type: hold, samples: 30}
    - {type: move, to: 0.05, samples: 15}
    - {type: hold, samples: 60}
    - {type: move, to: 0.15, samples: 20}
    - {type: hold, samples: 60}
    - {type: move, to: 0.0, samples: 15}
    - {type: hold, samples: 60}
    - {type: move, to: -0.1, samples: 25}
    - {type: hold, samples: 116}
  q2:
    type: segments
    pieces:
    - {type: hold, samples: 401, value: 0}
predictor: {type: self_tuning, horizon: 2, initial_covariance: 1.0e6}
controller:
  rules: ../../rules/paper.yaml
  parameters: {K: 0.6, eps: 0.0001, a0: -1, b0: 1, N: 60, delta: 0.001}
