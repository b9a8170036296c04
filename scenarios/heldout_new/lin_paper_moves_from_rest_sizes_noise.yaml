# Tests: the paper's loop, sensor noise sigma 0.01: moves from rest of sizes 0.2 to 52 (0.2 in 10 samples, 2.8 in 30, -15 in 60, +52 in 25, -40 in 40), each after a rest.
name: heldout_new_lin_paper_moves_from_rest_sizes_noise
steps: 700
sample_time: 1.0
plant: {type: arx, a: [0.45181, 0.47546], b: [-0.04560, -0.00404]}
servo: {type: proportional, kp: -20.9}
trajectory:
  type: segments
  pieces:
    - {type: hold, samples: 40}
    - {type: move, to: 0.2, samples: 10}
    - {type: hold, samples: 80}
    - {type: move, to: 3, samples: 30}
    - {type: hold, samples: 100}
    - {type: move, to: -12, samples: 60}
    - {type: hold, samples: 120}
    - {type: move, to: 40, samples: 25}
    - {type: hold, samples: 150}
    - {type: move, to: 0, samples: 40}
    - {type: hold, samples: 46}
sensor: {noise: {std: 0.01, seed: 41}}
predictor: {type: self_tuning, horizon: 1}
controller:
  rules: ../../rules/paper.yaml
  parameters: {K: 0.6, eps: 0.01, a0: -30, b0: 30, N: 60}
