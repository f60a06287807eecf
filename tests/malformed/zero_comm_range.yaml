# expect-line: 5
# expect: swarm.comm_range: must be greater than 0
extends: base/tiny.yaml
swarm:
  comm_range: 0
