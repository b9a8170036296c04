# Tests: the arm, accurate servo: both joints move from rest with different timings (q1 0.7 rad in 80 samples from k = 30; q2 -0.5 rad in 25 from k = 70, during q1's move), then overlapping returns of different lengths.
name: heldout_new_arm_accurate_both_staggered
steps: 500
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
    - {type: move, to: 0.7, samples: 80}
    - {type: hold, samples: 120}
    - {type: move, to: -0.2, samples: 60}
    - {type: hold, samples: 211}
  q2:
    type: segments
    pieces:
    - {type: hold, samples: 70}
    - {type: move, to: -0.5, samples: 25}
    - {type: hold, samples: 100}
    - {type: move, to: 0.4, samples: 100}
    - {type: hold, samples: 206}
predictor: {type: self_tuning, horizon: 2, initial_covariance: 1.0e6}
controller:
  rules: ../../rules/paper.yaml
  parameters: {K: 0.6, eps: 0.0001, a0: -1, b0: 1, N: 60, delta: 0.001}
