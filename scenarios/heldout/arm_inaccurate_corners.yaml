# The arm, inaccurate servo: q1 on ramps with corners, q2 on a sine (a formula beside the pieces).
name: heldout_arm_inaccurate_corners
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
      - {type: ramp, samples: 80, to: 0.5}
      - {type: hold, samples: 60}
      - {type: ramp, samples: 120, to: -0.4}
      - {type: ramp, samples: 80, to: 0}
      - {type: hold, samples: 61}
  q2: {type: sine, amplitude: 0.3, period: 1.5}
predictor: {type: self_tuning, horizon: 2, initial_covariance: 1.0e6}
controller:
  rules: ../../rules/paper.yaml
  parameters: {K: 0.6, eps: 0.0001, a0: -1, b0: 1, N: 60, delta: 0.001}
