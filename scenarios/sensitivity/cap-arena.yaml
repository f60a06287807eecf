# Success against the step cap and the arena (docs/sensitivity.md): random walk and adaptive with
# food at 3.75 and 4.5 m in arenas of radius 5-15 m, every world run once to the largest cap. Nothing
# a robot does depends on the cap, so a world run to 30 000 steps that found the food at step t
# also finds it at t when run to any cap C >= t: success at each cap 2 000-30 000 comes from these
# runs (swarmbt.experiments.sensitivity_figures, tests/test_sensitivity.py proves the equivalence).
#   nice -n 10 swarmbt sweep scenarios/sensitivity/cap-arena.yaml --workers 1 --db results/sensitivity-cap-arena.sqlite
name: sensitivity-cap-arena
description: random walk and adaptive, food 3.75 and 4.5 m, arena radius 5-15 m, one run to 30 000 steps, 20 seeds
scenarios: [../random_walk.yaml, ../adaptive.yaml]
seeds: 20
steps: 30000
grid:
  world.arena_radius: [5.0, 7.5, 10.0, 15.0]
  world.food.distance: [3.75, 4.5]
