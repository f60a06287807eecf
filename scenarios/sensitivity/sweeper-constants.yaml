# The sweeper's boundary against its constants (docs/sensitivity.md): the spring attraction a, the
# clock force c and the clock period T (base and per hop together), one at a time around the shipped
# values (a 3.75, c 0.125, T 1000 + 1000 a hop), each variant a scenario name of its own
# (sweeper-a-x0.5 ...); the first grid is the shipped sweeper. The paper gives none of them.
#   nice -n 10 swarmbt sweep scenarios/sensitivity/sweeper-constants.yaml --workers 1 --db results/sensitivity-sweeper.sqlite
name: sensitivity-sweeper
description: sweeper with a, c and T scaled one at a time, food 2.0-4.75 m, 20 seeds
scenarios: [../sweeper.yaml]
seeds: 20
grids:
- world.food.distance: [2.0, 2.25, 2.5, 2.75, 3.0, 3.25, 3.5, 3.75, 4.0, 4.25, 4.5, 4.75]
- world.food.distance: [2.0, 2.25, 2.5, 2.75, 3.0, 3.25, 3.5, 3.75, 4.0, 4.25, 4.5, 4.75]
  per_scenario:
    ../sweeper.yaml:
      name: sweeper-a-x0_5
      phases.sweeper.tree.with.spring_a: 1.875
- world.food.distance: [2.0, 2.25, 2.5, 2.75, 3.0, 3.25, 3.5, 3.75, 4.0, 4.25, 4.5, 4.75]
  per_scenario:
    ../sweeper.yaml:
      name: sweeper-a-x0_75
      phases.sweeper.tree.with.spring_a: 2.8125
- world.food.distance: [2.0, 2.25, 2.5, 2.75, 3.0, 3.25, 3.5, 3.75, 4.0, 4.25, 4.5, 4.75]
  per_scenario:
    ../sweeper.yaml:
      name: sweeper-a-x1_5
      phases.sweeper.tree.with.spring_a: 5.625
- world.food.distance: [2.0, 2.25, 2.5, 2.75, 3.0, 3.25, 3.5, 3.75, 4.0, 4.25, 4.5, 4.75]
  per_scenario:
    ../sweeper.yaml:
      name: sweeper-a-x2
      phases.sweeper.tree.with.spring_a: 7.5
- world.food.distance: [2.0, 2.25, 2.5, 2.75, 3.0, 3.25, 3.5, 3.75, 4.0, 4.25, 4.5, 4.75]
  per_scenario:
    ../sweeper.yaml:
      name: sweeper-c-x0_5
      phases.sweeper.tree.with.clock_c: 0.0625
- world.food.distance: [2.0, 2.25, 2.5, 2.75, 3.0, 3.25, 3.5, 3.75, 4.0, 4.25, 4.5, 4.75]
  per_scenario:
    ../sweeper.yaml:
      name: sweeper-c-x2
      phases.sweeper.tree.with.clock_c: 0.25
- world.food.distance: [2.0, 2.25, 2.5, 2.75, 3.0, 3.25, 3.5, 3.75, 4.0, 4.25, 4.5, 4.75]
  per_scenario:
    ../sweeper.yaml:
      name: sweeper-c-x4
      phases.sweeper.tree.with.clock_c: 0.5
- world.food.distance: [2.0, 2.25, 2.5, 2.75, 3.0, 3.25, 3.5, 3.75, 4.0, 4.25, 4.5, 4.75]
  per_scenario:
    ../sweeper.yaml:
      name: sweeper-T-x0_5
      phases.sweeper.tree.with.clock_period_base: 500.0
      phases.sweeper.tree.with.clock_period_per_hop: 500.0
- world.food.distance: [2.0, 2.25, 2.5, 2.75, 3.0, 3.25, 3.5, 3.75, 4.0, 4.25, 4.5, 4.75]
  per_scenario:
    ../sweeper.yaml:
      name: sweeper-T-x2
      phases.sweeper.tree.with.clock_period_base: 2000.0
      phases.sweeper.tree.with.clock_period_per_hop: 2000.0
