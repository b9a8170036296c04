# expect: 65 :4:1: error: more than one YAML document
---
steps: 10
---
steps: 20
