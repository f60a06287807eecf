# expect-line: 6
# expect: tab is used for indentation
extends: base/tiny.yaml
swarm:
  robots: 4
	 pullers: 1
