name: wall_between_nest_and_food
description: >-
  the gradient algorithm (paper 3.1) in a 4 m x 2.4 m room with a 1.6 m wall between the nest and
  the food that blocks bodies and, with swarm.occlusion, messages: the beacons' food gradient routes
  round the wall's ends, so a beacon just behind the wall holds a hop count well above what its
  straight-line distance to the food would give. The point is the field, not the food brought home:
  walkers steer towards the neighbour with the lowest hop count, and that neighbour may lie round
  the wall, so few carriers get home (docs/worlds.md)
seed: 0
steps: 600
world:
  arena: {rectangle: {width: 4.0, height: 2.4}}
  nest: {at: [-1.5, 0.0], radius: 0.15}
  food: {at: [0.45, 0.0], radius: 0.1}
  obstacles:
    - {segment: [[0.0, -0.8], [0.0, 0.8]], thickness: 0.04}
swarm:
  robots: 20
  comm_range: 1.5
  body_radius: 0.035
  max_speed: 0.05
  pullers: 2
  occlusion: true
  start: {scatter: {at: [-0.6, 0.0], radius: 1.3}}   # over the nest's side and round the wall: the field forms within a few hundred steps
signals:
  nest_gradient: {gradient: {source: at_nest, relay: beacon}}
  food_gradient: {gradient: {source: at_food, relay: beacon}}
phases:
  initial: gradient
  gradient:
    tree: gradient
