# Tests: the arm, inaccurate servo: kbc's q1 reading saturates at 0.35 rad (k = 50..250) while q1 moves to 0.5 and back.
# It failed the gate (x0.0023): the clipped, constant reading was learned from (gain 0.155 -> 0.007) and the
# augment sat at its bound; the stale gate now takes a reading that repeats while the model expects motion
# as a stuck sensor.
name: heldout_fresh_arm_inaccurate_saturate_q1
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
    - {type: hold, samples: 30}
    - {type: move, to: 0.5, samples: 80}
    - {type: hold, samples: 80}
    - {type: move, to: 0.0, samples: 80}
    - {type: hold, samples: 131}
  q2: {type: sine, amplitude: 0.3, period: 1.5}
faults:
  - {kind: sensor_saturate, from: 50, to: 250, axis: 0, low: -1, high: 0.35}
predictor: {type: self_tuning, horizon: 2, initial_covariance: 1.0e6}
controller:
  rules: ../../rules/paper.yaml
  parameters: {K: 0.6, eps: 0.0001, a0: -1, b0: 1, N: 60, delta: 0.001}
