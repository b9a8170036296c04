# A zero outside the unit circle (z = 2.5) on steps.
name: heldout_nonminimum_phase_steps
steps: 600
sample_time: 1.0
plant: {type: arx, a: [0.7, 0.2], b: [0.04, -0.1]}
servo: {type: proportional, kp: -4}
trajectory: {type: step, amplitude: 10, period: 100}
predictor: {type: self_tuning, horizon: 1}
controller:
  rules: ../../rules/paper.yaml
  parameters: {K: 0.6, eps: 0.01, a0: -30, b0: 30, N: 60}
