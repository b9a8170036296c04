# expect: 65 :3:8: error: YAML syntax error: the referenced anchor is not defined
steps: 10
plant: *default_plant
