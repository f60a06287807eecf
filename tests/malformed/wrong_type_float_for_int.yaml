# expect-line: 5
# expect: expected a whole number, got the number 4.5
extends: base/tiny.yaml
swarm:
  robots: 4.5
