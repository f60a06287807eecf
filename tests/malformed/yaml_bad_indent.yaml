# expect-line: 5
# expect: YAML syntax error
swarm:
    robots: 4
  comm_range: 1.0
