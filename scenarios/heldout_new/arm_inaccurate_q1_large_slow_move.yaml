# Tests: the arm, inaccurate servo (both links' masses +30 %, inertias +30 % and +40 %): q1 makes a large slow move from rest (1.2 rad in 120 samples) and back to 0.2 in 90, while q2 holds at 0.3 from its start.
name: heldout_new_arm_inaccurate_q1_large_slow_move
steps: 500
sample_time: 0.01
plant:
  type: two_link_arm
  links:
    - {length: 1.0, com: 0.5, mass: 20, inertia: 0.8}
    - {length: 1.0, com: 0.5, mass: 10, inertia: 0.2}
  gravity: 9.81
  initial: [0.0, 0.3]
servo:
  type: computed_torque
  kp: 986.96
  kd: 62.83
  model:
    links:
      - {length: 1.0, com: 0.5, mass: 26, inertia: 1.04}
      - {length: 1.0, com: 0.5, mass: 13, inertia: 0.28}
    gravity: 9.81
trajectory:
  q1:
    type: segments
    pieces:
    - {type: hold, samples: 40}
    - {type: move, to: 1.2, samples: 120}
    - {type: hold, samples: 100}
    - {type: move, to: 0.2, samples: 90}
    - {type: hold, samples: 151}
  q2:
    type: segments
    initial: 0.3
    pieces:
    - {type: hold, samples: 501}
predictor: {type: self_tuning, horizon: 2, initial_covariance: 1.0e6}
controller:
  rules: ../../rules/paper.yaml
  parameters: {K: 0.6, eps: 0.0001, a0: -1, b0: 1, N: 60, delta: 0.001}
