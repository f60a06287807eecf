# expect-line: 5
# expect: swarm.robots: expected a whole number, got the text '4'
extends: base/tiny.yaml
swarm:
  robots: "4"
