# A third-order loop whose zero (-2.5) lies outside the unit circle: its one-step inverse is unstable,
# and `kbc validate` says so.
name: unstable_inverse
steps: 300
plant: {type: arx, a: [0.5, 0.1, 0.05], b: [0.1, 0.25]}
servo: {type: proportional, kp: 1}
trajectory: {type: sine, amplitude: 10, period: 60}
predictor: {type: self_tuning, horizon: 1, output_order: 3}
controller:
  rules: ../../rules/paper.yaml
