# Passes since the bias gate (predictor.bias_gate; x37.2, x0.433 before it). Without it (trace.csv): within
# 10 samples of the bias (k = 130, mid-move) the model relearns with it (gain 0.95 -> 0.76) and moves the true
# output about 1.5 off Xd for the whole fault; when the bias ends (k = 220, at rest) the model is refuted and
# never trusted again. With it, the offset is taken out 8 samples after each jump (reading_offset in the trace).
# Tests: a bias of -1.5 on kbc's reading that starts mid-move (k = 130) and ends during the rest after it (k = 220).
name: heldout_fresh_bias_motion_into_rest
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
  - {kind: sensor_bias, from: 130, to: 220, value: -1.5}
predictor: {type: self_tuning, horizon: 1}
controller:
  rules: ../../rules/paper.yaml
  parameters: {K: 0.6, eps: 0.01, a0: -30, b0: 30, N: 60}
