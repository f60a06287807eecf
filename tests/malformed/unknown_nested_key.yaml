# expect-line: 5
# expect: swarm.robotz: unknown key 'robotz' (did you mean 'robots'?)
extends: base/tiny.yaml
swarm:
  robotz: 4
