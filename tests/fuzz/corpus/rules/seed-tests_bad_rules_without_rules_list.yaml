# expect: 65 :3:1: error: looks like a rule file
# A rule file without its top-level `rules:` list (kbc validate then reads it as a scenario).
kbc: 1
templates: {node: {c: 0}}
parameters: {K: 0.6}
