# Corners: ramps up and down with holds between them (a trapezoid, then a triangle).
name: heldout_corners
steps: 600
sample_time: 1.0
plant: {type: arx, a: [0.45181, 0.47546], b: [-0.04560, -0.00404]}
servo: {type: proportional, kp: -20.9}
trajectory:
  type: segments
  pieces:
    - {type: hold, samples: 30}
    - {type: ramp, samples: 60, to: 20}
    - {type: hold, samples: 60}
    - {type: ramp, samples: 120, to: -20}
    - {type: ramp, samples: 60, to: 10}
    - {type: ramp, samples: 60, to: -10}
    - {type: ramp, samples: 40, to: 0}
    - {type: hold, samples: 171}
predictor: {type: self_tuning, horizon: 1}
controller:
  rules: ../../rules/paper.yaml
  parameters: {K: 0.6, eps: 0.01, a0: -30, b0: 30, N: 60}
