# A loop whose gain from reference to output is negative (a plant of the other sign under positive
# feedback that is still stable): the paper's search assumes a larger reference gives a larger output,
# so without the supervision rules it runs to the bound every sample and keeps the root (c = 0).
name: negative_gain
steps: 300
plant: {type: arx, a: [0.5], b: [-0.1, -0.03]}
servo: {type: proportional, kp: 1}
trajectory: {type: sine, amplitude: 5, period: 60}
predictor: {type: self_tuning, horizon: 1}
controller:
  rules: ../../rules/paper.yaml
  parameters: {turn_search: 1}  # the supervision rule this case shows, off by default
