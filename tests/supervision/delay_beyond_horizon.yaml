# The paper's plant with one more sample of delay, predicted one sample ahead: the search cannot see
# what a reference does, and `kbc validate` says so. The identified model's gain at the horizon is a
# small fraction of its gain one sample later, so the rule horizon_too_short passes Xd through from the
# first trusted sample: improvement 1.0, where searching anyway (and disengaging on harm) gave 0.35.
name: delay_beyond_horizon
steps: 300
plant: {type: arx, a: [0.45181, 0.47546], b: [0, -0.0456, -0.00404]}
servo: {type: proportional, kp: -10}
trajectory: {type: sine, amplitude: 10, period: 60}
predictor: {type: self_tuning, horizon: 1}
controller:
  rules: ../../rules/paper.yaml
