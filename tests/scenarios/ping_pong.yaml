# A colony that switches back and forth every step: gradient -> search once no walker has been
# heard of for 20 steps, search -> gradient while the flood 'found' is raised. Once the food is
# found and the walkers are gone, both hold at once, and `swarmbt validate` warns.
name: ping_pong
extends: ../../scenarios/include/paper.yaml
steps: 2000
signals:
  found: {flood: {}}
  walker_gradient: {gradient: {source: hears_walker, relay: beacon, max_hops: 8}}
phases:
  initial: gradient
  gradient:
    tree: gradient
    switch:
      - {to: search, when: {signal: walker_gradient, zero_for: 20}}
  search:
    tree: search
    switch:
      - {to: gradient, when: {flood: found}}
trees:
  search:
    selector:
      - sequence: [at_food, {emit_flood: found}]
      - random_walk
