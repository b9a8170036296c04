# expect: 65 :3:5: error: not valid UTF-8
steps: 10
step√( 10
