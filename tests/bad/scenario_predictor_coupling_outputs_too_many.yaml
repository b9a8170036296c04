# expect: 65 :12:12: error: predictor: output_order + input_order (x axes with coupling, + x other axes with coupling: outputs) + offset must be at most 8 parameters; these need 9
name: bad
steps: 10
sample_time: 0.01
plant: {type: two_link_arm}
servo: {type: computed_torque, kp: 986.96, kd: 62.83}
trajectory:
  q1: {type: sine, amplitude: 0.5, period: 1}
  q2: {type: sine, amplitude: 0.5, period: 1}
controller:
  rules: support/rules.yaml
predictor: {type: self_tuning, horizon: 2, coupling: outputs, input_order: 3, offset: true}
