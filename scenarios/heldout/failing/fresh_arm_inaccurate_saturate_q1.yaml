# FAILS the held-out gate badly (q1 x0.0023, MS 0.0007 -> 0.32 rad^2; oracle x2.76). Diagnosis (trace.csv): once
# q1's reading clips at 0.35 (k = 83, mid-move) the model learns from the clipped, constant reading: its gain
# falls from 0.155 to 0.007 within 4 samples, it stays trusted (no outlier, no stale verdict), and the search
# drives the augment to its bound b0 = +1 rad: the true q1 goes to 1.5 rad against Xd 0.5 for 120 samples
# (k = 90..210). disengage_on_harm never fires: the error it sees is that of the clipped reading.
# Tests: the arm, inaccurate servo: kbc's q1 reading saturates at 0.35 rad (k = 50..250) while q1 moves to 0.5 and back.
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
  rules: ../../../rules/paper.yaml
  parameters: {K: 0.6, eps: 0.0001, a0: -1, b0: 1, N: 60, delta: 0.001}
