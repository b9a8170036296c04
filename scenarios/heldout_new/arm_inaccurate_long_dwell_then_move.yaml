# Tests: the arm, inaccurate servo (link 1 mass and inertia -30 %): a 380-sample dwell at q = (0.3, -0.2) (the wrong gravity model leaves only a small settling to learn from), then q1 moves 0.5 rad in 50 samples and q2 0.5 rad in 35 from 10 samples later.
name: heldout_new_arm_inaccurate_long_dwell_then_move
steps: 600
sample_time: 0.01
plant:
  type: two_link_arm
  links:
    - {length: 1.0, com: 0.5, mass: 20, inertia: 0.8}
    - {length: 1.0, com: 0.5, mass: 10, inertia: 0.2}
  gravity: 9.81
  initial: [0.3, -0.2]
servo:
  type: computed_torque
  kp: 986.96
  kd: 62.83
  model:
    links:
      - {length: 1.0, com: 0.5, mass: 14, inertia: 0.56}
      - {length: 1.0, com: 0.5, mass: 10, inertia: 0.2}
    gravity: 9.81
trajectory:
  q1:
    type: segments
    initial: 0.3
    pieces:
    - {type: hold, samples: 380}
    - {type: move, to: 0.8, samples: 50}
    - {type: hold, samples: 171}
  q2:
    type: segments
    initial: -0.2
    pieces:
    - {type: hold, samples: 390}
    - {type: move, to: 0.3, samples: 35}
    - {type: hold, samples: 176}
predictor: {type: self_tuning, horizon: 2, initial_covariance: 1.0e6}
controller:
  rules: ../../rules/paper.yaml
  parameters: {K: 0.6, eps: 0.0001, a0: -1, b0: 1, N: 60, delta: 0.001}
