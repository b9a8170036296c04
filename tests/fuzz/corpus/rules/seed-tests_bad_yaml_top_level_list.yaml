# expect: 65 :2:1: error: must be a map
- steps: 10
- plant: {type: arx, a: [0.45181, 0.47546], b: [-0.04560, -0.00404]}
