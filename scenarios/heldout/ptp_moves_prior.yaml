# ptp_moves with the nominal prior: the closed loop the plant and kp imply (alpha = a - kp b, beta = kp b), so
# the moves from rest are helped from the first one; a cold model has nothing to identify while the loop rests.
name: heldout_ptp_moves_prior
steps: 600
sample_time: 1.0
plant: {type: arx, a: [0.45181, 0.47546], b: [-0.04560, -0.00404]}
servo: {type: proportional, kp: -20.9}
trajectory:
  type: segments
  pieces:
    - {type: hold, samples: 40}
    - {type: move, to: 15, samples: 40}
    - {type: hold, samples: 80}
    - {type: move, to: -10, samples: 30}
    - {type: hold, samples: 80}
    - {type: move, to: 5, velocity: 0.5, acceleration: 0.05}
    - {type: hold, samples: 80}
    - {type: move, to: 0, samples: 60}
    - {type: hold, samples: 200}
predictor: {type: self_tuning, horizon: 1, prior: nominal}
controller:
  rules: ../../rules/paper.yaml
  parameters: {K: 0.6, eps: 0.01, a0: -30, b0: 30, N: 60}
