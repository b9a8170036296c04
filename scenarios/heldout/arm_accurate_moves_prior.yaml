# arm_accurate_moves with the nominal prior: each joint's loop q'' = Kp (r - q) - Kd q' as the servo's model
# implies it, the acceleration held over each 10 ms sample (1.322352, -0.421048, 0.049348, 0.049348).
name: heldout_arm_accurate_moves_prior
steps: 420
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
    - {type: hold, samples: 20}
    - {type: move, to: 0.6, samples: 60}
    - {type: hold, samples: 40}
    - {type: move, to: -0.3, samples: 60}
    - {type: hold, samples: 40}
    - {type: move, to: 0.2, samples: 60}
    - {type: hold, samples: 40}
    - {type: move, to: 0, samples: 60}
    - {type: hold, samples: 40}
  q2:
    type: segments
    pieces:
    - {type: hold, samples: 20}
    - {type: move, to: -0.4, samples: 60}
    - {type: hold, samples: 40}
    - {type: move, to: 0.5, samples: 60}
    - {type: hold, samples: 40}
    - {type: move, to: 0.0, samples: 60}
    - {type: hold, samples: 40}
    - {type: move, to: 0.2, samples: 60}
    - {type: hold, samples: 40}
predictor: {type: self_tuning, horizon: 2, initial_covariance: 1.0e6, prior: nominal}
controller:
  rules: ../../rules/paper.yaml
  parameters: {K: 0.6, eps: 0.0001, a0: -1, b0: 1, N: 60, delta: 0.001}
