# expect: 65 support/rules_binding_unknown_names.yaml:34:11: error: controller.answer: unknown template 'nod' (did you mean 'node'?)
# The rule base is valid on its own; the scenario pairs it with the knowledge-based controller, whose
# bindings it does not fit. kbc run would fail on it, so kbc validate must too.
steps: 10
plant: {type: arx, a: [0.45181, 0.47546], b: [-0.04560, -0.00404]}
servo: {type: proportional, kp: -20.9}
trajectory: {type: sine, amplitude: 20, period: 60}
predictor: {type: self_tuning, horizon: 1}
controller:
  rules: support/rules_binding_unknown_names.yaml
  parameters: {K: 0.6, eps: 0.01, a0: -30, b0: 30, N: 60}
