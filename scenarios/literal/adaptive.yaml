# The adaptive algorithm as section 3.3 of the paper writes it: the literal gradient and sweeper
# (scenarios/literal/gradient.yaml, sweeper.yaml), a robot switches to the sweeper when its walker
# gradient has been 0 for several steps (20; open in the paper) whatever else it knows, no 'sweeping'
# flood, no walk for robots out of reach of a puller, the walker gradient without a hop cap of its
# own (the format's default), and a puller gives up when its clock has turned twice. Every switch
# off: docs/ablation.md; the sweeper's open constants keep their shipped values, as no setting
# searched makes its springs a line (docs/literal-search.md).
name: literal-adaptive
description: the adaptive algorithm as the paper writes it (paper 3.3), every addition switched off
extends: ../include/paper.yaml
steps: 17000
stop: {after_found: 1000}
signals:
  walker_gradient: {gradient: {source: hears_walker, relay: beacon}}
  sweeping: {flood: {}}   # declared for the tree's switched-off flood; nobody raises it
  give_up: {flood: {}}
  puller_gradient: {gradient: {source: puller, relay: all}}   # read only by the switched-off walk
phases:
  initial: gradient
  gradient:
    tree:
      name: gradient
      with: {nest_anchor: false, food_anchor: false, walker_join_rule: false, nest_beacons: false,
             walker_join_min: 0}
    switch:
      - to: sweeper
        when: {signal: walker_gradient, zero_for: 20}
  sweeper:
    tree:
      name: adaptive_sweeper
      with: {sweeping_flood: false, give_up_by_line: false, lost_puller_walk: false,
             relative_springs: false, pullers_apart: false, line_stalled: false, nest_coin: false,
             clock_waits_for_nest: false, nest_anchor: false, food_anchor: false, walker_join_rule: false,
             nest_beacons: false, walker_join_min: 0}
    switch:
      - {to: random_walk, when: {flood: give_up}}
  random_walk:
    tree: random_walk
