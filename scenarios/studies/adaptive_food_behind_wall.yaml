name: adaptive_food_behind_wall
description: >-
  the adaptive algorithm (paper 3.3) in the paper's world with the food 2 m east of the nest and a
  3 m wall across the way, 1.3 m from the nest; run it with swarm.occlusion false and true to see
  what a wall that also stops messages changes (docs/worlds.md)
extends: ../adaptive.yaml
world:
  food: {distance: 2.0, bearing: 0.0, radius: 0.1}
  obstacles:
    - {segment: [[1.3, -1.5], [1.3, 1.5]], thickness: 0.04}
swarm:
  occlusion: false
