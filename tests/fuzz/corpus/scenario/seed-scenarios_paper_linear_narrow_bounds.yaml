# Bounds too narrow for the trajectory: each edge of the square wave needs an augment near 10, but
# [a0, b0] = [-3, 3]. Section III.B's bound-adjust rule picks one of three actions by bound_action:
# 1 widens the bound (by `widen`, up to the hard limits), 2 asks the operator (here a stand-in that
# answers with the bound times controller.operator.factor), 3 stops and takes the best c; 0 is off.
name: paper_linear_narrow_bounds
steps: 400
sample_time: 1.0
plant: {type: arx, a: [0.45181, 0.47546], b: [-0.04560, -0.00404]}
servo: {type: proportional, kp: -20.9}
trajectory: {type: step, amplitude: 10, period: 100}
predictor: {type: self_tuning, horizon: 1}
controller:
  rules: ../rules/paper.yaml
  parameters: {K: 0.6, eps: 0.01, a0: -3, b0: 3, N: 60, bound_action: 1}
  operator: {factor: 2}
