# Tests (own choice): the arm, inaccurate servo (link 2 mass and inertia -30 %), starting away from its reference: q = (0.4, -0.3) while Xd holds at 0, so the joints move with Xd at rest; then q1 moves 0.5 rad in 40 samples and q2 -0.2 rad in 60.
name: heldout_new_arm_inaccurate_starts_off_reference
steps: 400
sample_time: 0.01
plant:
  type: two_link_arm
  links:
    - {length: 1.0, com: 0.5, mass: 20, inertia: 0.8}
    - {length: 1.0, com: 0.5, mass: 10, inertia: 0.2}
  gravity: 9.81
  initial: [0.4, -0.3]
servo:
  type: computed_torque
  kp: 986.96
  kd: 62.83
  model:
    links:
      - {length: 1.0, com: 0.5, mass: 20, inertia: 0.8}
      - {length: 1.0, com: 0.5, mass: 7, inertia: 0.14}
    gravity: 9.81
trajectory:
  q1:
    type: segments
    pieces:
    - {type: hold, samples: 100}
    - {type: move, to: 0.5, samples: 40}
    - {type: hold, samples: 261}
  q2:
    type: segments
    pieces:
    - {type: hold, samples: 150}
    - {type: move, to: -0.2, samples: 60}
    - {type: hold, samples: 191}
predictor: {type: self_tuning, horizon: 2, initial_covariance: 1.0e6}
controller:
  rules: ../../rules/paper.yaml
  parameters: {K: 0.6, eps: 0.0001, a0: -1, b0: 1, N: 60, delta: 0.001}
