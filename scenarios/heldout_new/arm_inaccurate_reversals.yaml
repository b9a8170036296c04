# Tests: the arm, inaccurate servo (both links' masses -20 %, inertias -25 %): reversals with no rest between: q1 moves to 0.8 and straight back to -0.4, then to 0.3; q2 ramps up to 0.3, straight down to -0.3, back to 0.
name: heldout_new_arm_inaccurate_reversals
steps: 450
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
      - {length: 1.0, com: 0.5, mass: 16, inertia: 0.6}
      - {length: 1.0, com: 0.5, mass: 8, inertia: 0.15}
    gravity: 9.81
trajectory:
  q1:
    type: segments
    pieces:
    - {type: hold, samples: 25}
    - {type: move, to: 0.8, samples: 40}
    - {type: move, to: -0.4, samples: 40}
    - {type: move, to: 0.3, samples: 30}
    - {type: hold, samples: 316}
  q2:
    type: segments
    pieces:
    - {type: hold, samples: 50}
    - {type: ramp, to: 0.3, samples: 100}
    - {type: ramp, to: -0.3, samples: 100}
    - {type: ramp, to: 0.0, samples: 50}
    - {type: hold, samples: 151}
predictor: {type: self_tuning, horizon: 2, initial_covariance: 1.0e6}
controller:
  rules: ../../rules/paper.yaml
  parameters: {K: 0.6, eps: 0.0001, a0: -1, b0: 1, N: 60, delta: 0.001}
