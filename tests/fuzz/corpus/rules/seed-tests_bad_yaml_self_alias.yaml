# expect: 65 :2:15: error: refers to itself
steps: &a [1, *a]
