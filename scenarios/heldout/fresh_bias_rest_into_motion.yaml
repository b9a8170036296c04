# Passes since the bias gate (predictor.bias_gate; x21.2, x0.632 before it). Without it (trace.csv): at the
# bias's start (k = 80, at rest) the outlier gate refuses the jump on 3 samples of 4 for 15 samples, then
# relearns the model with the bias in it (gain 0.95 -> 1.01 at k = 92) and kbc holds the true output about 2
# below Xd until the bias ends at k = 140. With it, the model from before the jump predicts the readings less
# the jump for 8 samples: reading_offset is 2 from k = 88 and 0 again from k = 148.
# Tests: a bias of +2 on kbc's reading that starts during a rest (k = 80) and ends mid-move (k = 140); the move starts at k = 110.
name: heldout_fresh_bias_rest_into_motion
steps: 400
sample_time: 1.0
plant: {type: arx, a: [0.45181, 0.47546], b: [-0.04560, -0.00404]}
servo: {type: proportional, kp: -20.9}
trajectory:
  type: segments
  pieces:
    - {type: hold, samples: 20}
    - {type: move, to: 8, samples: 30}
    - {type: hold, samples: 60}
    - {type: move, to: -8, samples: 60}
    - {type: hold, samples: 230}
faults:
  - {kind: sensor_bias, from: 80, to: 140, value: 2}
predictor: {type: self_tuning, horizon: 1}
controller:
  rules: ../../rules/paper.yaml
  parameters: {K: 0.6, eps: 0.01, a0: -30, b0: 30, N: 60}
