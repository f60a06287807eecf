name: rectangle_corner_nest
description: >-
  the gradient algorithm (paper 3.1) in a rectangular room with the nest in its south-west corner,
  two pillars beside the way to the food and a wall beyond it: beacons and carriers find their way
  around them
seed: 0
steps: 400
stop: {after_found: 250}
world:
  arena: {rectangle: {width: 4.0, height: 3.0}}
  nest: {at: [-1.6, -1.1], radius: 0.15}
  food: {at: [-0.6, -0.3], radius: 0.1}
  obstacles:
    - {segment: [[0.2, -1.0], [0.2, 0.6]], thickness: 0.04}
    - {circle: {at: [-0.6, -1.0], radius: 0.12}}
    - {circle: {at: [-1.4, -0.2], radius: 0.12}}
swarm:
  robots: 20
  comm_range: 1.5
  body_radius: 0.035
  max_speed: 0.05
  pullers: 2
signals:
  nest_gradient: {gradient: {source: at_nest, relay: beacon}}
  food_gradient: {gradient: {source: at_food, relay: beacon}}
phases:
  initial: gradient
  gradient:
    tree: gradient
