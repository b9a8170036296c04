# expect: 65 :4:1: error: tab
steps: 10
controller:
	rules: support/rules.yaml
