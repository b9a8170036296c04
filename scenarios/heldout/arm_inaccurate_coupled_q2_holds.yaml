# Written after coupling: outputs, not tuned on: q2 moves to 0.4 rad and holds there while q1 makes
# point-to-point moves (trapezoids), so q2 moves only where q1's acceleration pushes it; the inaccurate servo model, with the
# nominal prior, the constant term and the other joint's output increments (docs/arm.md).
name: heldout_arm_inaccurate_coupled_q2_holds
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
    - {type: hold, samples: 60}
    - {type: move, to: 0.8, velocity: 2.0, acceleration: 12.0}
    - {type: hold, samples: 60}
    - {type: move, to: -0.6, velocity: 2.5, acceleration: 15.0}
    - {type: hold, samples: 70}
    - {type: move, to: 0.1, velocity: 1.5, acceleration: 8.0}
    - {type: hold, samples: 150}
  q2:
    type: segments
    pieces:
    - {type: move, to: 0.4, samples: 40}
    - {type: hold, samples: 461}
predictor: {type: self_tuning, horizon: 2, initial_covariance: 1.0e6, prior: nominal, offset: true, coupling: outputs}
controller:
  rules: ../../rules/paper.yaml
  parameters: {K: 0.6, eps: 0.0001, a0: -1, b0: 1, N: 60, delta: 0.001}
