# expect: 65 :8:68: error: predictor.prior: nominal: the nominal loop has a term in X(k-2), beyond the predictor's output_order 1
name: bad
steps: 10
plant: {type: arx, a: [0.45181, 0.47546], b: [-0.04560, -0.00404]}
servo: {type: proportional, kp: -20.9}
trajectory: {type: sine, amplitude: 20, period: 60}
controller: {rules: support/rules.yaml}
predictor: {type: self_tuning, horizon: 1, output_order: 1, prior: nominal}
