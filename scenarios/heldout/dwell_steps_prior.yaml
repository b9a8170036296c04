# dwell_steps with the nominal prior: its first step (error 10 at k = 50, before a cold model knows anything
# of the loop) alone caps a cold start near x16; from the nominal loop every step is helped.
name: heldout_dwell_steps_prior
steps: 600
sample_time: 1.0
plant: {type: arx, a: [0.45181, 0.47546], b: [-0.04560, -0.00404]}
servo: {type: proportional, kp: -20.9}
trajectory:
  type: segments
  pieces:
    - {type: hold, samples: 50, value: 0}
    - {type: hold, samples: 150, value: 10}
    - {type: hold, samples: 150, value: -5}
    - {type: hold, samples: 150, value: 15}
    - {type: hold, samples: 101, value: 0}
predictor: {type: self_tuning, horizon: 1, prior: nominal}
controller:
  rules: ../../rules/paper.yaml
  parameters: {K: 0.6, eps: 0.01, a0: -30, b0: 30, N: 60}
