name: random_walk
description: every robot random-walks (the last resort; no coordination)
extends: include/paper.yaml
steps: 20000
stop: {after_found: 1000}
phases:
  initial: random_walk
  random_walk:
    tree: random_walk
