# expect: 65 :12:54: error: predictor.coupling must be false, true or references (the other axes' references), or outputs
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
predictor: {type: self_tuning, horizon: 2, coupling: output}
