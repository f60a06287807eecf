name: gradient_then_random_walk
description: >-
  the adaptive algorithm without its sweeper: when no walkers are left the colony goes straight
  from the gradient algorithm to random walk
extends: ../include/paper.yaml
steps: 20000
stop: {after_found: 1000}
signals:
  walker_gradient: {gradient: {source: hears_walker, relay: beacon, max_hops: 8}}
phases:
  initial: gradient
  gradient:
    tree: gradient
    switch:
      - to: random_walk
        when: {signal: walker_gradient, zero_for: 20}
  random_walk:
    tree: random_walk
