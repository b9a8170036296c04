# Tests: a second-order plant (open-loop poles 0.8 +- 0.2j; closed loop with kp = 2 at 0.75 +- 0.44j, gain 0.69), sensor noise sigma 0.2: a 300-sample dwell at 0 (only noise to learn from), then a chirp of amplitude 5 from 0.005 to 0.12 cycles per sample.
name: heldout_new_lin_second_order_dwell_then_chirp_noise
steps: 800
sample_time: 1.0
plant: {type: arx, a: [1.6, -0.68], b: [0.05, 0.04]}
servo: {type: proportional, kp: 2}
trajectory:
  type: segments
  pieces:
    - {type: hold, samples: 300}
    - {type: chirp, samples: 501, amplitude: 5, f0: 0.005, f1: 0.12}
sensor: {noise: {std: 0.2, seed: 17}}
predictor: {type: self_tuning, horizon: 1}
controller:
  rules: ../../rules/paper.yaml
  parameters: {K: 0.6, eps: 0.01, a0: -30, b0: 30, N: 60}
