# The small scenario in a walled world: a rectangle arena, three kinds of obstacle, the nest off
# the centre and two food sources, for the pictures' tests of every shape (drawn from views made by hand).
name: walled
description: a 6 m by 4 m room with a polygon, a wall and a pillar; the nest off the centre; two sources
seed: 3
steps: 400
world:
  arena: {rectangle: {width: 6.0, height: 4.0}}
  obstacles:
    - polygon: [[-2.4, 0.6], [-1.6, 0.6], [-1.6, 1.4], [-2.4, 1.4]]
    - segment: [[0.5, 1.5], [2.5, 1.5]]
      thickness: 0.12
    - circle: {at: [-1.5, -1.2], radius: 0.3}
  nest: {radius: 0.2, at: [1.0, -0.5]}
  food:
    - {at: [2.2, 0.4], radius: 0.15}
    - {at: [-0.6, 1.5], radius: 0.12, appears: 50}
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
