# expect-line: 4
# expect: pullers (9) cannot exceed robots (4)
extends: base/tiny.yaml
swarm:
  pullers: 9
