# The scaling study (docs/scaling.md): gradient, sweeper and adaptive for swarms of 20, 50, 100,
# 200, 500 and 1,000 robots, with the food at distances scaled to each swarm's reach, 20 seeds a
# point. `swarmbt report` draws each algorithm's region boundary (where its success falls below
# one half) against the swarm size: region_boundaries.png.
#   swarmbt sweep scenarios/scaling-sweep.yaml --workers N      (or --dask ADDRESS: docs/clusters.md)
#   swarmbt report results/scaling.sqlite --plots docs/img/scaling
#
# One grid per swarm size N; each sets what has to grow with N, by the rules docs/scaling.md
# states ("Size rules"), fixed before the study runs:
#
# * distances: g(N) = 1.75*sqrt(N/20) m (the gradient's reach) x 0.6, 0.8, 1, 1.3, 1.6;
#   s(N) = 0.17*N m (the sweeper's line) x 0.6, 0.8, 0.9, 1, 1.15; one point between the groups;
# * world.arena_radius = N/4 m; the nest and food gradients' max_hops = max(40, N/2);
# * per_scenario, each algorithm its own step cap, T(N) = 1000 + 200*N steps a turn of the line:
#     gradient: steps = 2500*sqrt(N/20) (up to 500), ending earlier by stop.quiet_for =
#               max(500, 4*F(N)/v) (up to 100; F(N) = 1.5*sqrt(N/5) m the field's radius, v = 0.05 m/step)
#     sweeper:  steps = 13000*T(N)/T(20) (up to 1000)
#     adaptive: steps = 17000*T(N)/T(20) (up to 1000), and
#               signals.walker_gradient.gradient.max_hops = ceil(8*sqrt(N/20)) (the field's width in hops)
#
# The grids of 500 and 1,000 robots are beyond a laptop: run them on a cluster. The smaller grids
# can run first from a sweep file of their own with `--db results/scaling.sqlite`: they are the
# same cells, so their runs count here.
name: scaling
description: gradient, sweeper and adaptive x 20-1,000 robots x food distances scaled to each swarm's reach, 20 seeds
scenarios: [gradient.yaml, sweeper.yaml, adaptive.yaml]
seeds: 20
grids:
  - swarm.robots: [20]
    world.arena_radius: [5.0]
    world.food.distance: [1.0, 1.5, 1.75, 2.0, 2.25, 2.5, 2.75, 3.0, 3.25, 3.5, 4.0]
    per_scenario:
      gradient.yaml: {steps: 2500, stop.quiet_for: 500}
      sweeper.yaml: {steps: 13000}
      adaptive.yaml: {steps: 17000, signals.walker_gradient.gradient.max_hops: 8}
  - swarm.robots: [50]
    world.arena_radius: [12.5]
    world.food.distance: [1.75, 2.25, 2.75, 3.5, 4.5, 4.75, 5.0, 6.75, 7.75, 8.5, 9.75]
    per_scenario:
      gradient.yaml: {steps: 4000, stop.quiet_for: 500}
      sweeper.yaml: {steps: 29000}
      adaptive.yaml: {steps: 38000, signals.walker_gradient.gradient.max_hops: 13}
  - swarm.robots: [100]
    world.arena_radius: [25.0]
    signals.nest_gradient.gradient.max_hops: [50]
    signals.food_gradient.gradient.max_hops: [50]
    world.food.distance: [2.25, 3.25, 4.0, 5.0, 6.25, 8.0, 10.0, 14.0, 15.0, 17.0, 20.0]
    per_scenario:
      gradient.yaml: {steps: 6000, stop.quiet_for: 600}
      sweeper.yaml: {steps: 55000}
      adaptive.yaml: {steps: 72000, signals.walker_gradient.gradient.max_hops: 18}
  - swarm.robots: [200]
    world.arena_radius: [50.0]
    signals.nest_gradient.gradient.max_hops: [100]
    signals.food_gradient.gradient.max_hops: [100]
    world.food.distance: [3.25, 4.5, 5.5, 7.25, 8.75, 13.0, 20.0, 27.0, 31.0, 34.0, 39.0]
    per_scenario:
      gradient.yaml: {steps: 8000, stop.quiet_for: 800}
      sweeper.yaml: {steps: 107000}
      adaptive.yaml: {steps: 140000, signals.walker_gradient.gradient.max_hops: 26}
  - swarm.robots: [500]
    world.arena_radius: [125.0]
    signals.nest_gradient.gradient.max_hops: [250]
    signals.food_gradient.gradient.max_hops: [250]
    world.food.distance: [5.25, 7.0, 8.75, 11.0, 14.0, 27.0, 51.0, 68.0, 76.0, 85.0, 98.0]
    per_scenario:
      gradient.yaml: {steps: 12500, stop.quiet_for: 1200}
      sweeper.yaml: {steps: 263000}
      adaptive.yaml: {steps: 344000, signals.walker_gradient.gradient.max_hops: 40}
  - swarm.robots: [1000]
    world.arena_radius: [250.0]
    signals.nest_gradient.gradient.max_hops: [500]
    signals.food_gradient.gradient.max_hops: [500]
    world.food.distance: [7.5, 10.0, 12.0, 16.0, 20.0, 45.0, 100.0, 140.0, 150.0, 170.0, 200.0]
    per_scenario:
      gradient.yaml: {steps: 18000, stop.quiet_for: 1700}
      sweeper.yaml: {steps: 523000}
      adaptive.yaml: {steps: 684000, signals.walker_gradient.gradient.max_hops: 57}
