name: gradient
description: the gradient algorithm alone (paper 3.1) -- fast, but only reaches food near the nest
extends: include/paper.yaml
steps: 4000
stop: {after_found: 2000}
phases:
  initial: gradient
  gradient:
    tree: gradient
