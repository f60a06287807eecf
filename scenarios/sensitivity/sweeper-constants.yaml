# The sweeper's boundary against its constants (docs/sensitivity.md): the spring attraction a, the
# clock force c and the clock period T (base and per hop together), one at a time around the shipped
# values (a 3.75, c 0.125, T 1000 + 1000 a hop); the paper gives none of them. Each variant is a
# scenario name of its own (sweeper-a-x0_5: a times 0.5), and sets its constant as a grid key of one
# value, so the runs record it and the report can tell a variant from the shipped sweeper (the first
# grid). Food 2-4.5 m in 0.5 m steps, not 0.25 m: 2400 runs would take an hour of one core.
#   nice -n 10 swarmbt sweep scenarios/sensitivity/sweeper-constants.yaml --workers 1 --db results/sensitivity-sweeper.sqlite
name: sensitivity-sweeper
description: sweeper with a, c and T scaled one at a time, food 2.0-4.5 m, 20 seeds
scenarios: [../sweeper.yaml]
seeds: 20
grids:
- world.food.distance: [2.0, 2.5, 3.0, 3.5, 4.0, 4.5]
- world.food.distance: [2.0, 2.5, 3.0, 3.5, 4.0, 4.5]
  phases.sweeper.tree.with.spring_a: [1.875]
  per_scenario: {../sweeper.yaml: {name: sweeper-a-x0_5}}
- world.food.distance: [2.0, 2.5, 3.0, 3.5, 4.0, 4.5]
  phases.sweeper.tree.with.spring_a: [2.8125]
  per_scenario: {../sweeper.yaml: {name: sweeper-a-x0_75}}
- world.food.distance: [2.0, 2.5, 3.0, 3.5, 4.0, 4.5]
  phases.sweeper.tree.with.spring_a: [5.625]
  per_scenario: {../sweeper.yaml: {name: sweeper-a-x1_5}}
- world.food.distance: [2.0, 2.5, 3.0, 3.5, 4.0, 4.5]
  phases.sweeper.tree.with.spring_a: [7.5]
  per_scenario: {../sweeper.yaml: {name: sweeper-a-x2}}
- world.food.distance: [2.0, 2.5, 3.0, 3.5, 4.0, 4.5]
  phases.sweeper.tree.with.clock_c: [0.0625]
  per_scenario: {../sweeper.yaml: {name: sweeper-c-x0_5}}
- world.food.distance: [2.0, 2.5, 3.0, 3.5, 4.0, 4.5]
  phases.sweeper.tree.with.clock_c: [0.25]
  per_scenario: {../sweeper.yaml: {name: sweeper-c-x2}}
- world.food.distance: [2.0, 2.5, 3.0, 3.5, 4.0, 4.5]
  phases.sweeper.tree.with.clock_c: [0.5]
  per_scenario: {../sweeper.yaml: {name: sweeper-c-x4}}
- world.food.distance: [2.0, 2.5, 3.0, 3.5, 4.0, 4.5]
  phases.sweeper.tree.with.clock_period_base: [500]
  phases.sweeper.tree.with.clock_period_per_hop: [500]
  per_scenario: {../sweeper.yaml: {name: sweeper-T-x0_5}}
- world.food.distance: [2.0, 2.5, 3.0, 3.5, 4.0, 4.5]
  phases.sweeper.tree.with.clock_period_base: [2000]
  phases.sweeper.tree.with.clock_period_per_hop: [2000]
  per_scenario: {../sweeper.yaml: {name: sweeper-T-x2}}
