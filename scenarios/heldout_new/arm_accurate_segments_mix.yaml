# Tests: the arm, accurate servo: trajectories of segments mixing hold, ramp, move and sine pieces (q1 a ramp into a move, a sine about a level, a ramp back; q2 a move from k = 0, a ramp back, a short fast move).
name: heldout_new_arm_accurate_segments_mix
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
    - {type: hold, samples: 20}
    - {type: ramp, to: 0.2, samples: 60}
    - {type: move, to: 0.6, samples: 30}
    - {type: hold, samples: 50}
    - {type: sine, samples: 100, amplitude: 0.1, period: 0.5}
    - {type: ramp, to: 0.3, samples: 80}
    - {type: hold, samples: 161}
  q2:
    type: segments
    pieces:
    - {type: move, to: -0.3, samples: 50}
    - {type: hold, samples: 70}
    - {type: ramp, to: 0.0, samples: 80}
    - {type: hold, samples: 40}
    - {type: move, to: 0.25, samples: 18}
    - {type: hold, samples: 243}
predictor: {type: self_tuning, horizon: 2, initial_covariance: 1.0e6}
controller:
  rules: ../../rules/paper.yaml
  parameters: {K: 0.6, eps: 0.0001, a0: -1, b0: 1, N: 60, delta: 0.001}
