# Tests: a first-order plant with positive input gain and servo gain (a = 0.8, b = 0.1, kp = 2: closed-loop pole 0.6,
# DC gain 0.5) on triangle ramps, with measurement noise sigma = 0.2.
name: heldout_fresh_first_order_triangle_noise
steps: 700
sample_time: 1.0
plant: {type: arx, a: [0.8], b: [0.1]}
servo: {type: proportional, kp: 2}
trajectory:
  type: segments
  pieces:
    - {type: hold, samples: 50}
    - {type: ramp, to: 10, samples: 50}
    - {type: ramp, to: -10, samples: 100}
    - {type: ramp, to: 10, samples: 100}
    - {type: ramp, to: -10, samples: 100}
    - {type: ramp, to: 0, samples: 50}
    - {type: hold, samples: 251}
sensor: {noise: {std: 0.2, seed: 47}}
predictor: {type: self_tuning, horizon: 1}
controller:
  rules: ../../rules/paper.yaml
  parameters: {K: 0.6, eps: 0.01, a0: -30, b0: 30, N: 60}
