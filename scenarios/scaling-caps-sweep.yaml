# The scaling study's cap-sensitivity points (docs/scaling.md, "Did a cap decide a failure?"): at
# each swarm size, each algorithm at one food distance of the study's grid where it fails, with its
# step cap doubled and everything else as in scenarios/scaling-sweep.yaml. If success here is
# the study's at the same point, the cap did not decide its failures.
#   swarmbt sweep scenarios/scaling-caps-sweep.yaml --db results/scaling-caps.sqlite
#   python scripts/cap_failures.py results/scaling.sqlite --caps results/scaling-caps.sqlite
#
# The distances, fixed by the study's rules before it ran: the gradient at 1.3 g(N) (its grid's
# fourth point, past its predicted reach), the sweeper and adaptive at s(N) (the line's predicted
# end, the sweeper grid's fourth point). Kept in a database of its own: the report would otherwise
# pool these runs with the study's at the same distance.
name: scaling-caps
description: the scaling study's cap-sensitivity points, each algorithm's step cap doubled, 20 seeds
scenarios: [gradient.yaml, sweeper.yaml, adaptive.yaml]
seeds: 20
grids:
  - swarm.robots: [20]
    world.arena_radius: [5.0]
    per_scenario:
      gradient.yaml: {steps: 5000, stop.quiet_for: 500, world.food.distance: 2.25}
      sweeper.yaml: {steps: 26000, world.food.distance: 3.5}
      adaptive.yaml: {steps: 34000, signals.walker_gradient.gradient.max_hops: 8, world.food.distance: 3.5}
  - swarm.robots: [50]
    world.arena_radius: [12.5]
    per_scenario:
      gradient.yaml: {steps: 8000, stop.quiet_for: 500, world.food.distance: 3.5}
      sweeper.yaml: {steps: 58000, world.food.distance: 8.5}
      adaptive.yaml: {steps: 76000, signals.walker_gradient.gradient.max_hops: 13, world.food.distance: 8.5}
  - swarm.robots: [100]
    world.arena_radius: [25.0]
    signals.nest_gradient.gradient.max_hops: [50]
    signals.food_gradient.gradient.max_hops: [50]
    per_scenario:
      gradient.yaml: {steps: 12000, stop.quiet_for: 600, world.food.distance: 5.0}
      sweeper.yaml: {steps: 110000, world.food.distance: 17.0}
      adaptive.yaml: {steps: 144000, signals.walker_gradient.gradient.max_hops: 18, world.food.distance: 17.0}
  - swarm.robots: [200]
    world.arena_radius: [50.0]
    signals.nest_gradient.gradient.max_hops: [100]
    signals.food_gradient.gradient.max_hops: [100]
    per_scenario:
      gradient.yaml: {steps: 16000, stop.quiet_for: 800, world.food.distance: 7.25}
      sweeper.yaml: {steps: 214000, world.food.distance: 34.0}
      adaptive.yaml: {steps: 280000, signals.walker_gradient.gradient.max_hops: 26, world.food.distance: 34.0}
