# expect: 65 :4:1: error: unknown key 'rule'
kbc: 1
templates: {node: {c: 0}}
rule:
  - name: typo_in_section_name
    match: {n: node}
    then: [{set: {n.c: 1}}]
rules:
  - name: fine
    match: {n: node}
    then: [{set: {n.c: 1}}]
