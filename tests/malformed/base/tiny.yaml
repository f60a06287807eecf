# A tiny valid scenario: the base that the malformed cases extend or copy.
name: tiny
description: four robots, two phases; used by the malformed-file tests
seed: 7
steps: 20
world:
  arena_radius: 2.0
  food: {distance: 1.0, bearing: 0.5, radius: 0.1}
swarm:
  robots: 4
  pullers: 1
signals:
  nest_gradient: {gradient: {source: at_nest, relay: beacon}}
  give_up: {flood: {}}
phases:
  initial: search
  search:
    tree: search
    switch:
      - to: rest
        when: {flood: give_up}
  rest:
    tree: rest
trees:
  search:
    selector:
      - sequence: [at_food, drop_food]
      - random_walk
  rest: hold_position
