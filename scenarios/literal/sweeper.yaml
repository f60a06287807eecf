# The sweeper algorithm as section 3.2 of the paper writes it: every switch of the sweep and gradient
# trees off (docs/ablation.md). Springs summed over every robot heard, pullers among them; the two
# robots at the nest hold (each holds while it hears at most one other there), a third makes all
# move on; the pullers' clock turns with T = period_base + period_per_hop x the puller's nest
# gradient from the first step; the plain beacon rules while a food gradient is heard. Constants the
# paper leaves open (a, b, c, T, the range) keep their shipped values: a search over them, judged only
# on whether the line forms, stays connected and turns, found none that makes a line of these springs
# (docs/literal-search.md).
name: literal-sweeper
description: the sweeper algorithm as the paper writes it (paper 3.2), every addition switched off
extends: ../include/paper.yaml
steps: 13000
stop: {after_found: 1000}
swarm:
  initial_role: beacon
phases:
  initial: sweeper
  sweeper:
    tree:
      name: sweeper
      with: {relative_springs: false, pullers_apart: false, line_stalled: false, nest_coin: false,
             clock_waits_for_nest: false, nest_anchor: false, food_anchor: false, walker_join_rule: false,
             nest_beacons: false, walker_join_min: 0}
