# Tests: the arm, accurate servo, sensor noise 0.0005 rad: kbc's q2 reading sticks during a rest (k = 60) until mid-move (k = 110).
name: heldout_fresh_arm_accurate_stuck_q2_into_motion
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
    - {type: hold, samples: 100}
    - {type: move, to: -0.4, samples: 60}
    - {type: hold, samples: 241}
  q2:
    type: segments
    pieces:
    - {type: hold, samples: 80}
    - {type: move, to: 0.6, samples: 60}
    - {type: hold, samples: 80}
    - {type: move, to: 0.0, samples: 60}
    - {type: hold, samples: 121}
sensor: {noise: {std: 0.0005, seed: 43}}
faults:
  - {kind: sensor_stuck, from: 60, to: 110, axis: 1}
predictor: {type: self_tuning, horizon: 2, initial_covariance: 1.0e6}
controller:
  rules: ../../rules/paper.yaml
  parameters: {K: 0.6, eps: 0.0001, a0: -1, b0: 1, N: 60, delta: 0.001}
