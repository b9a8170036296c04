# The paper's two-link arm (Section VI, Fig. 7) under computed-torque control at 100 Hz, which receives
# only the position reference; joint-space trajectory: sinusoids of 0.5 and 0.4 rad, period 2 s over 3 s.
# The servo's model is the plant's own: the computed torque decouples the joints exactly.
name: paper_robot_accurate_sine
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
      - {length: 1.0, com: 0.5, mass: 10, inertia: 0.2}
    gravity: 9.81
trajectory:
  q1: {type: sine, amplitude: 0.5, period: 2}
  q2: {type: sine, amplitude: -0.4, period: 2}
# The RLS starts from P(0) = 1e6 I, not the default 1e4 I: the arm's signals are radians (|phi|^2 ~ 1e-4),
# so with 1e4 the prior theta = 0 weighs as much as the first samples and the first trusted model's gain
# is far too small (README, "The two-link arm"). Every robot scenario meets its figure for 3e5..3e6.
predictor: {type: self_tuning, horizon: 2, initial_covariance: 1.0e6}   # two samples ahead: see README, "Chatter"
controller:
  rules: ../rules/paper.yaml
  parameters: {K: 0.6, eps: 0.0001, a0: -1, b0: 1, N: 60, delta: 0.001}
