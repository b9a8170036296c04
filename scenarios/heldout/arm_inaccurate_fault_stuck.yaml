# The arm, inaccurate servo, on the paper's sine: kbc's reading of q2 sticks for half a second.
name: heldout_arm_inaccurate_fault_stuck
steps: 300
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
  q1: {type: sine, amplitude: 0.5, period: 2}
  q2: {type: sine, amplitude: -0.4, period: 2}
faults:
  - {kind: sensor_stuck, from: 120, to: 170, axis: 1}
predictor: {type: self_tuning, horizon: 2, initial_covariance: 1.0e6}
controller:
  rules: ../../rules/paper.yaml
  parameters: {K: 0.6, eps: 0.0001, a0: -1, b0: 1, N: 60, delta: 0.001}
