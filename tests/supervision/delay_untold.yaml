# Input delay 2 under the default predictor (horizon 1, delay 1): the identified model puts the delay
# in a small leading coefficient, beta0 ~ 0.07 beside beta1 ~ 0.9 on the first trusted sample, a zero at
# |beta1/beta0| ~ 12. The search on that model slammed c to the bound on that very sample (0.71 times
# the servo alone); the rule unstable_inverse passes Xd through from it.
name: delay_untold
steps: 600
plant: {type: arx, a: [0.45181, 0.47546], b: [0, -0.04560, -0.00404]}
servo: {type: proportional, kp: -20.9}
trajectory: {type: sine, amplitude: 20, period: 60}
predictor: {type: self_tuning, horizon: 1}
controller:
  rules: ../../rules/paper.yaml
