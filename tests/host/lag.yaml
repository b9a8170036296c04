# The scenario tests/host/sim_host.cpp runs: plant type 'lag' is the host's own (kbc::sim::register_plant).
# controller.rules is set by the host to the installed paper.yaml.
name: host_lag
steps: 300
plant: {type: lag, a: 0.9, b: 0.1}
servo: {type: proportional, kp: 2.0}
trajectory: {type: sine, amplitude: 10, period: 60}
predictor: {type: self_tuning, horizon: 1}
controller:
  rules: paper.yaml
  parameters: {K: 0.6, eps: 0.01, a0: -30, b0: 30, N: 60}
