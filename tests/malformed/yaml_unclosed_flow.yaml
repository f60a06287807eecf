# expect-line: 5
# expect: YAML syntax error
name: case
swarm: {robots: 4
phases:
  initial: search
