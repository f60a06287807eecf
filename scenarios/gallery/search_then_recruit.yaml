name: search_then_recruit
description: >-
  random-walk search first; the robot that touches the food floods 'found', and every robot that
  hears it switches to the gradient algorithm to build a beacon field and carry food home along it
extends: ../include/paper.yaml
steps: 20000
stop: {after_found: 2000}
world:
  food: {distance: 2.5}
signals:
  found: {flood: {}}
phases:
  initial: search
  search:
    tree: search
    switch:
      - {to: gradient, when: {flood: found}}
  gradient:
    tree: gradient
trees:
  search:
    selector:
      - label: "touching the food: tell everyone"
        sequence: [at_food, {emit_flood: found}]
      - random_walk
