# The calibration table of docs/calibration.md: the four algorithms at one distance in each of the
# paper's regions r2, r3 and r4, 20 seeds each.
#   swarmbt sweep scenarios/calibration-sweep.yaml && swarmbt report results/calibration.sqlite
name: calibration
description: gradient, sweeper, random walk and adaptive at 1.25, 2.5 and 3.75 m, 20 seeds
scenarios: [gradient.yaml, sweeper.yaml, random_walk.yaml, adaptive.yaml]
seeds: 20
grid:
  world.food.distance: [1.25, 2.5, 3.75]
