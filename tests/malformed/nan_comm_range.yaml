# expect-line: 5
# expect: must be a finite number, got nan
extends: base/tiny.yaml
swarm:
  comm_range: .nan
