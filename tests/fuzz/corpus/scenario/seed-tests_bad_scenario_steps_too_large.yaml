# expect: 65 :2:8: error: steps must be a finite number, got '1e400', which is too large
steps: 1e400
