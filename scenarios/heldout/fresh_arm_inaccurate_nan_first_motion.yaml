# Tests: the arm, inaccurate servo: a NaN burst (k = 40..46) on the joint readings exactly at the first motion of both joints.
name: heldout_fresh_arm_inaccurate_nan_first_motion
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
      - {length: 1.0, com: 0.5, mass: 7, inertia: 0.14}
    gravity: 9.81
trajectory:
  q1:
    type: segments
    pieces:
    - {type: hold, samples: 40}
    - {type: move, to: -0.5, samples: 70}
    - {type: hold, samples: 120}
    - {type: move, to: 0.2, samples: 50}
    - {type: hold, samples: 121}
  q2:
    type: segments
    pieces:
    - {type: hold, samples: 40}
    - {type: move, to: 0.9, samples: 90}
    - {type: hold, samples: 100}
    - {type: move, to: 0.3, samples: 70}
    - {type: hold, samples: 101}
faults:
  - {kind: measurement_nan, from: 40, to: 46}
predictor: {type: self_tuning, horizon: 2, initial_covariance: 1.0e6}
controller:
  rules: ../../rules/paper.yaml
  parameters: {K: 0.6, eps: 0.0001, a0: -1, b0: 1, N: 60, delta: 0.001}
