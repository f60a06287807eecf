# expect-line: 6
# expect: duplicate key 'robots'
extends: base/tiny.yaml
swarm:
  robots: 4
  robots: 5
