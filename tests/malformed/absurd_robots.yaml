# expect-line: 5
# expect: swarm.robots: must be at most 100000
extends: base/tiny.yaml
swarm:
  robots: 10_000_000
