# The ablation of the model's additions to the paper (docs/ablation.md): every algorithm as shipped
# and as the paper writes it (scenarios/literal/), the shipped scenarios with every switch off,
# the shipped ones without each addition in turn, and the literal ones with each addition in turn,
# each a scenario name of its own (shipped-minus-X, literal-...-plus-X), food at 1-4.5 m in 0.5 m steps
# (every other point of the paper's grid: the one-at-a-time rows are paired, 40 seeds x 8 distances each).
# A grid's cells that change nothing (the gradient has no sweeper switch) are the first grid's cells
# and run once. Switches, not copies of trees: a seed draws the same numbers in every variant, so
# every comparison is paired. Seeds: 40 a point here; the headline rows (literal, shipped) take 100
# from `swarmbt reproduce hoff2010 [--variant literal]`. Run: `swarmbt sweep scenarios/ablation-sweep.yaml`.
name: ablation
description: literal, shipped with every switch off, shipped, shipped minus each addition and literal plus each,
  x food distance 1.0-4.5 m in 0.5 m x 40 seeds (docs/ablation.md)
scenarios: [gradient.yaml, sweeper.yaml, adaptive.yaml, literal/gradient.yaml, literal/sweeper.yaml, literal/adaptive.yaml]
seeds: 40
grids:
- world.food.distance: [1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 4.5]
- world.food.distance: [1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 4.5]
  per_scenario:
    gradient.yaml:
      name: gradient-switches-off
      phases.gradient.tree.with.nest_anchor: false
      phases.gradient.tree.with.food_anchor: false
      phases.gradient.tree.with.walker_join_rule: false
      phases.gradient.tree.with.nest_beacons: false
    sweeper.yaml:
      name: sweeper-switches-off
      phases.sweeper.tree.with.nest_anchor: false
      phases.sweeper.tree.with.food_anchor: false
      phases.sweeper.tree.with.walker_join_rule: false
      phases.sweeper.tree.with.nest_beacons: false
      phases.sweeper.tree.with.relative_springs: false
      phases.sweeper.tree.with.pullers_apart: false
      phases.sweeper.tree.with.line_stalled: false
      phases.sweeper.tree.with.nest_coin: false
      phases.sweeper.tree.with.clock_waits_for_nest: false
    adaptive.yaml:
      name: adaptive-switches-off
      phases.gradient.tree.with.nest_anchor: false
      phases.sweeper.tree.with.nest_anchor: false
      phases.gradient.tree.with.food_anchor: false
      phases.sweeper.tree.with.food_anchor: false
      phases.gradient.tree.with.walker_join_rule: false
      phases.sweeper.tree.with.walker_join_rule: false
      phases.gradient.tree.with.nest_beacons: false
      phases.sweeper.tree.with.nest_beacons: false
      phases.sweeper.tree.with.relative_springs: false
      phases.sweeper.tree.with.pullers_apart: false
      phases.sweeper.tree.with.line_stalled: false
      phases.sweeper.tree.with.nest_coin: false
      phases.sweeper.tree.with.clock_waits_for_nest: false
      phases.sweeper.tree.with.sweeping_flood: false
      phases.sweeper.tree.with.give_up_by_line: false
      phases.sweeper.tree.with.lost_puller_walk: false
      phases.gradient.switch.0.when.any.0.all.1.above: -1
      signals.walker_gradient.gradient.max_hops: 40
- world.food.distance: [1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 4.5]
  per_scenario:
    gradient.yaml:
      name: gradient-minus-nest_anchor
      phases.gradient.tree.with.nest_anchor: false
    sweeper.yaml:
      name: sweeper-minus-nest_anchor
      phases.sweeper.tree.with.nest_anchor: false
    adaptive.yaml:
      name: adaptive-minus-nest_anchor
      phases.gradient.tree.with.nest_anchor: false
      phases.sweeper.tree.with.nest_anchor: false
- world.food.distance: [1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 4.5]
  per_scenario:
    gradient.yaml:
      name: gradient-minus-food_anchor
      phases.gradient.tree.with.food_anchor: false
    sweeper.yaml:
      name: sweeper-minus-food_anchor
      phases.sweeper.tree.with.food_anchor: false
    adaptive.yaml:
      name: adaptive-minus-food_anchor
      phases.gradient.tree.with.food_anchor: false
      phases.sweeper.tree.with.food_anchor: false
- world.food.distance: [1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 4.5]
  per_scenario:
    gradient.yaml:
      name: gradient-minus-walker_join_rule
      phases.gradient.tree.with.walker_join_rule: false
    sweeper.yaml:
      name: sweeper-minus-walker_join_rule
      phases.sweeper.tree.with.walker_join_rule: false
    adaptive.yaml:
      name: adaptive-minus-walker_join_rule
      phases.gradient.tree.with.walker_join_rule: false
      phases.sweeper.tree.with.walker_join_rule: false
- world.food.distance: [1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 4.5]
  per_scenario:
    gradient.yaml:
      name: gradient-minus-nest_beacons
      phases.gradient.tree.with.nest_beacons: false
    sweeper.yaml:
      name: sweeper-minus-nest_beacons
      phases.sweeper.tree.with.nest_beacons: false
    adaptive.yaml:
      name: adaptive-minus-nest_beacons
      phases.gradient.tree.with.nest_beacons: false
      phases.sweeper.tree.with.nest_beacons: false
- world.food.distance: [1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 4.5]
  per_scenario:
    sweeper.yaml:
      name: sweeper-minus-relative_springs
      phases.sweeper.tree.with.relative_springs: false
    adaptive.yaml:
      name: adaptive-minus-relative_springs
      phases.sweeper.tree.with.relative_springs: false
- world.food.distance: [1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 4.5]
  per_scenario:
    sweeper.yaml:
      name: sweeper-minus-pullers_apart
      phases.sweeper.tree.with.pullers_apart: false
    adaptive.yaml:
      name: adaptive-minus-pullers_apart
      phases.sweeper.tree.with.pullers_apart: false
- world.food.distance: [1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 4.5]
  per_scenario:
    sweeper.yaml:
      name: sweeper-minus-line_stalled
      phases.sweeper.tree.with.line_stalled: false
    adaptive.yaml:
      name: adaptive-minus-line_stalled
      phases.sweeper.tree.with.line_stalled: false
- world.food.distance: [1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 4.5]
  per_scenario:
    sweeper.yaml:
      name: sweeper-minus-nest_coin
      phases.sweeper.tree.with.nest_coin: false
    adaptive.yaml:
      name: adaptive-minus-nest_coin
      phases.sweeper.tree.with.nest_coin: false
- world.food.distance: [1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 4.5]
  per_scenario:
    sweeper.yaml:
      name: sweeper-minus-clock_waits_for_nest
      phases.sweeper.tree.with.clock_waits_for_nest: false
    adaptive.yaml:
      name: adaptive-minus-clock_waits_for_nest
      phases.sweeper.tree.with.clock_waits_for_nest: false
- world.food.distance: [1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 4.5]
  per_scenario:
    adaptive.yaml:
      name: adaptive-minus-sweeping_flood
      phases.sweeper.tree.with.sweeping_flood: false
- world.food.distance: [1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 4.5]
  per_scenario:
    adaptive.yaml:
      name: adaptive-minus-give_up_by_line
      phases.sweeper.tree.with.give_up_by_line: false
- world.food.distance: [1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 4.5]
  per_scenario:
    adaptive.yaml:
      name: adaptive-minus-lost_puller_walk
      phases.sweeper.tree.with.lost_puller_walk: false
- world.food.distance: [1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 4.5]
  per_scenario:
    adaptive.yaml:
      name: adaptive-minus-nest_gradient_guard
      phases.gradient.switch.0.when.any.0.all.1.above: -1
- world.food.distance: [1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 4.5]
  per_scenario:
    adaptive.yaml:
      name: adaptive-minus-walker_gradient_max_hops
      signals.walker_gradient.gradient.max_hops: 40
- world.food.distance: [1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 4.5]
  per_scenario:
    literal/gradient.yaml:
      name: literal-gradient-plus-nest_anchor
      phases.gradient.tree.with.nest_anchor: true
    literal/sweeper.yaml:
      name: literal-sweeper-plus-nest_anchor
      phases.sweeper.tree.with.nest_anchor: true
    literal/adaptive.yaml:
      name: literal-adaptive-plus-nest_anchor
      phases.gradient.tree.with.nest_anchor: true
      phases.sweeper.tree.with.nest_anchor: true
- world.food.distance: [1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 4.5]
  per_scenario:
    literal/gradient.yaml:
      name: literal-gradient-plus-food_anchor
      phases.gradient.tree.with.food_anchor: true
    literal/sweeper.yaml:
      name: literal-sweeper-plus-food_anchor
      phases.sweeper.tree.with.food_anchor: true
    literal/adaptive.yaml:
      name: literal-adaptive-plus-food_anchor
      phases.gradient.tree.with.food_anchor: true
      phases.sweeper.tree.with.food_anchor: true
- world.food.distance: [1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 4.5]
  per_scenario:
    literal/gradient.yaml:
      name: literal-gradient-plus-walker_join_rule
      phases.gradient.tree.with.walker_join_rule: true
    literal/sweeper.yaml:
      name: literal-sweeper-plus-walker_join_rule
      phases.sweeper.tree.with.walker_join_rule: true
    literal/adaptive.yaml:
      name: literal-adaptive-plus-walker_join_rule
      phases.gradient.tree.with.walker_join_rule: true
      phases.sweeper.tree.with.walker_join_rule: true
- world.food.distance: [1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 4.5]
  per_scenario:
    literal/gradient.yaml:
      name: literal-gradient-plus-nest_beacons
      phases.gradient.tree.with.nest_beacons: true
    literal/sweeper.yaml:
      name: literal-sweeper-plus-nest_beacons
      phases.sweeper.tree.with.nest_beacons: true
    literal/adaptive.yaml:
      name: literal-adaptive-plus-nest_beacons
      phases.gradient.tree.with.nest_beacons: true
      phases.sweeper.tree.with.nest_beacons: true
- world.food.distance: [1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 4.5]
  per_scenario:
    literal/sweeper.yaml:
      name: literal-sweeper-plus-relative_springs
      phases.sweeper.tree.with.relative_springs: true
    literal/adaptive.yaml:
      name: literal-adaptive-plus-relative_springs
      phases.sweeper.tree.with.relative_springs: true
- world.food.distance: [1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 4.5]
  per_scenario:
    literal/sweeper.yaml:
      name: literal-sweeper-plus-pullers_apart
      phases.sweeper.tree.with.pullers_apart: true
    literal/adaptive.yaml:
      name: literal-adaptive-plus-pullers_apart
      phases.sweeper.tree.with.pullers_apart: true
- world.food.distance: [1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 4.5]
  per_scenario:
    literal/sweeper.yaml:
      name: literal-sweeper-plus-line_stalled
      phases.sweeper.tree.with.line_stalled: true
    literal/adaptive.yaml:
      name: literal-adaptive-plus-line_stalled
      phases.sweeper.tree.with.line_stalled: true
- world.food.distance: [1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 4.5]
  per_scenario:
    literal/sweeper.yaml:
      name: literal-sweeper-plus-nest_coin
      phases.sweeper.tree.with.nest_coin: true
    literal/adaptive.yaml:
      name: literal-adaptive-plus-nest_coin
      phases.sweeper.tree.with.nest_coin: true
- world.food.distance: [1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 4.5]
  per_scenario:
    literal/sweeper.yaml:
      name: literal-sweeper-plus-clock_waits_for_nest
      phases.sweeper.tree.with.clock_waits_for_nest: true
    literal/adaptive.yaml:
      name: literal-adaptive-plus-clock_waits_for_nest
      phases.sweeper.tree.with.clock_waits_for_nest: true
- world.food.distance: [1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 4.5]
  per_scenario:
    literal/adaptive.yaml:
      name: literal-adaptive-plus-sweeping_flood
      phases.sweeper.tree.with.sweeping_flood: true
      phases.gradient.switch.0.when:
        any:
        - signal: walker_gradient
          zero_for: 20
        - flood: sweeping
- world.food.distance: [1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 4.5]
  per_scenario:
    literal/adaptive.yaml:
      name: literal-adaptive-plus-give_up_by_line
      phases.sweeper.tree.with.give_up_by_line: true
- world.food.distance: [1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 4.5]
  per_scenario:
    literal/adaptive.yaml:
      name: literal-adaptive-plus-lost_puller_walk
      phases.sweeper.tree.with.lost_puller_walk: true
- world.food.distance: [1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 4.5]
  per_scenario:
    literal/adaptive.yaml:
      name: literal-adaptive-plus-nest_gradient_guard
      phases.gradient.switch.0.when:
        all:
        - signal: walker_gradient
          zero_for: 20
        - signal: nest_gradient
          above: 0
- world.food.distance: [1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 4.5]
  per_scenario:
    literal/adaptive.yaml:
      name: literal-adaptive-plus-walker_gradient_max_hops
      signals.walker_gradient.gradient.max_hops: 8
