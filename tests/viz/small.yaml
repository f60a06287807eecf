# A small adaptive scenario for the picture tests: few robots, a small arena, a quick first switch.
name: small
description: eight robots; gradient, then sweeper when no walker is heard for 5 steps
seed: 3
steps: 400
world:
  arena_radius: 2.0
  nest: {radius: 0.15}
  food: {distance: 1.2, bearing: 0.8, radius: 0.1}
swarm:
  robots: 8
  comm_range: 0.6
  pullers: 1
signals:
  nest_gradient: {gradient: {source: at_nest, relay: beacon}}
  food_gradient: {gradient: {source: at_food, relay: beacon}}
  walker_gradient: {gradient: {source: hears_walker, relay: beacon, max_hops: 20}}
phases:
  initial: gradient
  gradient:
    tree: gradient
    switch:
      - to: sweeper
        when: {signal: walker_gradient, zero_for: 5}
  sweeper:
    tree: sweeper
