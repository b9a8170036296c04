# Tests: a second-order plant (open-loop poles 0.7, 0.5; closed loop with kp = 1.5 at 0.53 +- 0.39j, gain 0.6), sensor noise sigma 0.05: rest-move-rest seven times, steps of +1, +10, -4, +25, +0.3, -15, -17.3 in 10 to 50 samples.
name: heldout_new_lin_second_order_rest_move_rest_sizes
steps: 720
sample_time: 1.0
plant: {type: arx, a: [1.2, -0.35], b: [0.1, 0.05]}
servo: {type: proportional, kp: 1.5}
trajectory:
  type: segments
  pieces:
    - {type: hold, samples: 30}
    - {type: move, to: 1, samples: 20}
    - {type: hold, samples: 70}
    - {type: move, to: 11, samples: 35}
    - {type: hold, samples: 70}
    - {type: move, to: 7, samples: 15}
    - {type: hold, samples: 70}
    - {type: move, to: 32, samples: 50}
    - {type: hold, samples: 70}
    - {type: move, to: 32.3, samples: 10}
    - {type: hold, samples: 70}
    - {type: move, to: 17.3, samples: 40}
    - {type: hold, samples: 70}
    - {type: move, to: 0, samples: 30}
    - {type: hold, samples: 71}
sensor: {noise: {std: 0.05, seed: 29}}
predictor: {type: self_tuning, horizon: 1}
controller:
  rules: ../../rules/paper.yaml
  parameters: {K: 0.6, eps: 0.01, a0: -30, b0: 30, N: 60}
