# expect: 65 :2:1: error: must be a map
just some words, not a scenario
