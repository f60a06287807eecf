# The gradient's boundary against the radio range (docs/sensitivity.md): the shipped 1.5 m range
# was chosen so that the boundary falls at the paper's r2; here it runs at 1.0-2.0 m.
#   nice -n 10 swarmbt sweep scenarios/sensitivity/range.yaml --workers 1 --db results/sensitivity-range.sqlite
name: sensitivity-range
description: gradient, radio range 1.0-2.0 m, food 1.0-4.75 m, 20 seeds
scenarios: [../gradient.yaml]
seeds: 20
grid:
  swarm.comm_range: [1.0, 1.25, 1.5, 1.75, 2.0]
  world.food.distance: [1.0, 1.25, 1.5, 1.75, 2.0, 2.25, 2.5, 2.75, 3.0, 3.25, 3.5, 3.75, 4.0, 4.25, 4.5, 4.75]
