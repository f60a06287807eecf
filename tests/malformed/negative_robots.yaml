# expect-line: 5
# expect: swarm.robots: must be at least 1, got -3
extends: base/tiny.yaml
swarm:
  robots: -3
