# Tests: the arm, accurate servo: q1 moves to 0.5 and dwells while q2 makes trapezoid moves (velocity/acceleration limited).
name: heldout_fresh_arm_accurate_q2_trapezoid_q1_dwell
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
    - {type: move, to: 0.5, samples: 50}
    - {type: hold, samples: 451}
  q2:
    type: segments
    pieces:
    - {type: hold, samples: 80}
    - {type: move, to: 0.8, velocity: 2.0, acceleration: 10.0}
    - {type: hold, samples: 60}
    - {type: move, to: -0.6, velocity: 3.0, acceleration: 20.0}
    - {type: hold, samples: 60}
    - {type: move, to: 0.0, velocity: 1.5, acceleration: 8.0}
    - {type: hold, samples: 100}
predictor: {type: self_tuning, horizon: 2, initial_covariance: 1.0e6}
controller:
  rules: ../../rules/paper.yaml
  parameters: {K: 0.6, eps: 0.0001, a0: -1, b0: 1, N: 60, delta: 0.001}
