# Tests: the arm, inaccurate servo (link 2 30 % lighter), sensor noise 0.001 rad: q1 dwells at 0 while q2 makes trapezoid moves.
name: heldout_fresh_arm_inaccurate_q2_trapezoid_noise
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
      - {length: 1.0, com: 0.5, mass: 7, inertia: 0.14}
    gravity: 9.81
trajectory:
  q1:
    type: segments
    pieces:
    - {type: hold, samples: 501, value: 0}
  q2:
    type: segments
    pieces:
    - {type: hold, samples: 50}
    - {type: move, to: 0.7, velocity: 2.5, acceleration: 15.0}
    - {type: hold, samples: 80}
    - {type: move, to: -0.5, velocity: 2.5, acceleration: 15.0}
    - {type: hold, samples: 80}
    - {type: move, to: 0.1, velocity: 1.0, acceleration: 5.0}
    - {type: hold, samples: 100}
sensor: {noise: {std: 0.001, seed: 41}}
predictor: {type: self_tuning, horizon: 2, initial_covariance: 1.0e6}
controller:
  rules: ../../rules/paper.yaml
  parameters: {K: 0.6, eps: 0.0001, a0: -1, b0: 1, N: 60, delta: 0.001}
