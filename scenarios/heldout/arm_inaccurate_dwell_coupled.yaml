# arm_inaccurate_dwell with what the inaccurate model needs (docs/arm.md): the nominal prior, the constant term
# (the servo's wrong gravity torque) and the other joint's output increments (coupling: outputs, q1's
# acceleration pushing q2). The keys were chosen on this case and arm_inaccurate_moves: not held out.
name: heldout_arm_inaccurate_dwell_coupled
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
      - {type: move, to: 0.5, samples: 60}
      - {type: hold, samples: 341}
  q2:
    type: segments
    pieces:
      - {type: move, to: -0.3, samples: 60}
      - {type: hold, samples: 341}
predictor: {type: self_tuning, horizon: 2, initial_covariance: 1.0e6, prior: nominal, offset: true, coupling: outputs}
controller:
  rules: ../../rules/paper.yaml
  parameters: {K: 0.6, eps: 0.0001, a0: -1, b0: 1, N: 60, delta: 0.001}
