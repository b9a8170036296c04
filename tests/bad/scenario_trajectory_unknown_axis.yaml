# expect: 65 :12:3: error: trajectory: the subsystem has no axis 'qq2' (did you mean 'q2'?)
steps: 10
sample_time: 0.01
plant:
  type: two_link_arm
  links: [{length: 1.0, com: 0.5, mass: 20, inertia: 0.8}, {length: 1.0, com: 0.5, mass: 10, inertia: 0.2}]
servo: {type: computed_torque, kp: 986.96, kd: 62.83}
predictor: {type: oracle, horizon: 1}
trajectory:
  q1: {type: sine, amplitude: 0.5, period: 2}
  q2: {type: sine, amplitude: -0.4, period: 2}
  qq2: {type: step, amplitude: 1}
controller:
  rules: support/rules.yaml
