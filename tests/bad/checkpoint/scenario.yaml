# The scenario the checkpoints here are checked against (kbc validate scenario.yaml --checkpoint FILE): the
# paper's linear example for 40 samples, on the corpus's copy of the paper's rule base.
steps: 40
plant: {type: arx, a: [0.45181, 0.47546], b: [-0.04560, -0.00404]}
servo: {type: proportional, kp: -20.9}
trajectory: {type: sine, amplitude: 20, period: 60}
predictor: {type: self_tuning, horizon: 1}
controller:
  rules: ../support/rules.yaml
