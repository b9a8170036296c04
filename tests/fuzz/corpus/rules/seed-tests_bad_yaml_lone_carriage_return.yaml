# expect: 65 :3:4: error: file has a carriage return without a line feed
steps: 10
sample_time: 1
