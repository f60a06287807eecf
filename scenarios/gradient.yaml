name: gradient
description: the gradient algorithm alone (paper 3.1) -- fast, but only reaches food near the nest
extends: include/paper.yaml
steps: 2500
stop: {after_found: 1000}
phases:
  initial: gradient
  gradient:
    tree: gradient
