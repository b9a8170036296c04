# Tests: the arm, inaccurate servo, sample time 0.005: q1 a slow ramp then a hold, q2 a chirp (0.3 to 3 Hz) after a rest.
name: heldout_fresh_arm_inaccurate_ramp_chirp_fine_dt
steps: 800
sample_time: 0.005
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
    - {type: ramp, to: 0.4, samples: 600}
    - {type: hold, samples: 201}
  q2:
    type: segments
    pieces:
    - {type: hold, samples: 200}
    - {type: chirp, samples: 601, amplitude: 0.3, f0: 0.3, f1: 3.0}
predictor: {type: self_tuning, horizon: 2, initial_covariance: 1.0e6}
controller:
  rules: ../../rules/paper.yaml
  parameters: {K: 0.6, eps: 0.0001, a0: -1, b0: 1, N: 60, delta: 0.001}
