# expect-line: 4
# expect: unknown key 'swarmm' (did you mean 'swarm'?)
extends: base/tiny.yaml
swarmm:
  robots: 4
