name: two_finite_sources
description: >-
  the gradient algorithm with two small food sources that run out: the walkers empty the first
  they find, its food gradient fades, and they go on to the second; the world stops once both are
  empty and every unit is home
extends: ../include/paper.yaml
steps: 6000
stop: {food_gone: true}
world:
  food:
    - {distance: 0.8, bearing: 0.0, units: 3}
    - {distance: 0.8, bearing: 3.14159, units: 3}
phases:
  initial: gradient
  gradient:
    tree: gradient
