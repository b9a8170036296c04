# expect: 65 :8:51: error: predictor.prior has 2 numbers; the model has 4 parameters
name: bad
steps: 10
plant: {type: arx, a: [0.45181, 0.47546], b: [-0.04560, -0.00404]}
servo: {type: proportional, kp: -20.9}
trajectory: {type: sine, amplitude: 20, period: 60}
controller: {rules: support/rules.yaml}
predictor: {type: self_tuning, horizon: 1, prior: [0.5, 0.1]}
