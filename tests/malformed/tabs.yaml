# expect-line: 4
# expect: tab
swarm:
	robots: 4
