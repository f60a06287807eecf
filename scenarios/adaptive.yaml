name: adaptive
description: gradient first, sweeper when no walkers are left, random walk after two empty sweeps (paper 3.3)
extends: include/paper.yaml
steps: 17000
stop: {after_found: 1000}
signals:
  walker_gradient: {gradient: {source: hears_walker, relay: beacon, max_hops: 8}}
  give_up: {flood: {}}
phases:
  initial: gradient
  gradient:
    tree: gradient
    switch:
      - to: sweeper
        when: {signal: walker_gradient, zero_for: 20}
  sweeper:
    tree: adaptive_sweeper
    switch:
      - {to: random_walk, when: {flood: give_up}}
  random_walk:
    tree: random_walk
