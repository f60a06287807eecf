# The gradient algorithm as section 3.1 of the paper writes it: every switch of the gradient, beacon
# and walker trees off (docs/ablation.md). A walker joins the beacons when it hears 0, 1 or 2 of them
# (the paper's "only 1 or 2", with the 0 its section 3.1.2 adds: "some of them will decide to become
# beacons immediately because initially, there are no beacons"); a beacon hearing more than 4 leaves
# with 20 % a step, wherever it stands. Constants the paper leaves open keep their shipped values.
name: literal-gradient
description: the gradient algorithm as the paper writes it (paper 3.1), every addition switched off
extends: ../include/paper.yaml
steps: 2500
stop: {after_found: 1000}
phases:
  initial: gradient
  gradient:
    tree:
      name: gradient
      with: {nest_anchor: false, food_anchor: false, walker_join_rule: false, nest_beacons: false,
             walker_join_min: 0}
