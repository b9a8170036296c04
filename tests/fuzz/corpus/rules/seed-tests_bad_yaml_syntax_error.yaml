# expect: 65 :3:65: error: YAML syntax error: illegal flow end (the '[' at line 3, column 23 is not closed)
steps: 10
plant: {type: arx, a: [0.45181, 0.47546, b: [-0.04560, -0.00404]}
servo: {type: proportional, kp: -20.9}
