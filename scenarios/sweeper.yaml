name: sweeper
description: the sweeper algorithm alone (paper 3.2) -- a line of robots swept round the nest
extends: include/paper.yaml
steps: 13000
stop: {after_found: 1000}
swarm:
  initial_role: beacon
phases:
  initial: sweeper
  sweeper:
    tree: sweeper
