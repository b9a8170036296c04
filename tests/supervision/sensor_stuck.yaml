# kbc's measurement sticks for 150 samples of a sine (the servo's own sensor is fine). The model
# predicts motion, the reading repeats exactly: the stale gate treats the window as missing, so the
# model is not relearned from the stuck data and is not trusted again until it has proved itself after
# the window. Learning from the stuck window instead (stale_gate: false) gives a model of gain ~0 that is
# trusted after the window and slams c from bound to bound: 8.6 times worse than the servo alone.
name: sensor_stuck
steps: 600
plant: {type: arx, a: [0.45181, 0.47546], b: [-0.04560, -0.00404]}
servo: {type: proportional, kp: -20.9}
trajectory: {type: sine, amplitude: 20, period: 60}
faults:
  - {kind: sensor_stuck, from: 200, to: 350}
predictor: {type: self_tuning, horizon: 1}
controller:
  rules: ../../rules/paper.yaml
