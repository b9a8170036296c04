# The paper's linear example (Section VI) tracking a sinusoid. The paper does not give its
# trajectory; 20 sin(2 pi k / 60) over 300 samples gives a baseline MS of 4.5546, the closest of
# many simple references to the paper's 4.55485 (notes/control-theory.md) - not claimed to be it.
name: paper_linear_sine
steps: 300
sample_time: 1.0
plant: {type: arx, a: [0.45181, 0.47546], b: [-0.04560, -0.00404]}
servo: {type: proportional, kp: -20.9}
trajectory: {type: sine, amplitude: 20, period: 60}
predictor: {type: self_tuning, horizon: 1}
controller:
  rules: ../rules/paper.yaml
  parameters: {K: 0.6, eps: 0.01, a0: -30, b0: 30, N: 60}
