name: adaptive
description: gradient first, sweeper when no walkers are left, random walk after two empty sweeps (paper 3.3)
extends: include/paper.yaml
steps: 17000
stop: {after_found: 1000}
signals:
  walker_gradient: {gradient: {source: hears_walker, relay: beacon, max_hops: 8}}
  sweeping: {flood: {}}   # raised by every robot in the sweeper phase: the news that the sweep began
  give_up: {flood: {}}
  puller_gradient: {gradient: {source: puller, relay: all}}   # hops to a puller: a sweeper out of reach of both walks
phases:
  initial: gradient
  gradient:
    tree: gradient
    switch:
      - to: sweeper   # no walker heard of for 20 steps (in the field that knows the nest), or the news
        when:
          any:
            - all: [{signal: walker_gradient, zero_for: 20}, {signal: nest_gradient, above: 0}]
            - {flood: sweeping}
  sweeper:
    tree: adaptive_sweeper
    switch:
      - {to: random_walk, when: {flood: give_up}}
  random_walk:
    tree: random_walk
