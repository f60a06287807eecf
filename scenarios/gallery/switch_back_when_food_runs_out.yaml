name: switch_back_when_food_runs_out
description: >-
  random-walk search, then the gradient algorithm on the news 'found'; when no robot has carried
  food for a while, a beacon lowers the news and the colony searches again, finds the second
  source (which appears at step 400, on the other side of the nest) and exploits it in turn
extends: ../include/paper.yaml
steps: 3000
stop: {food_gone: true}
world:
  food:
    - {distance: 0.8, bearing: 0.0, units: 3}
    - {distance: 1.2, bearing: 3.14159, radius: 0.15, units: 3, appears: 400}
signals:
  found: {flood: {}}             # "there is food": raised by the robot that touches it, lowered when it is gone
  carried: {flood: {}}           # "a unit has been carried during this exploit": lowered with 'found'
  carry_news: {gradient: {source: carrying, relay: all}}   # hops to the nearest carrier; fades once none is left
phases:
  initial: search
  search:
    tree: search
    switch:
      - {to: exploit, when: {flood: found}}
  exploit:
    tree: exploit
    switch:
      - {to: search, when: {all: [{not: {flood: found}}, {in_phase_for: 50}]}}
trees:
  search:
    selector:
      - label: "touching food: tell everyone"
        sequence: [at_food, {emit_flood: found}]
      - label: "beacons: the nest's stay, the others leave the old field a few at a time"
        sequence:
          - role_is: beacon
          - selector:
              - sequence:
                  - inverter: at_nest
                  - inverter: {hears_signal: {signal: nest_gradient, at_most: 1}}
                  - chance: 0.02
                  - set_role: walker
              - hold_position
      - label: "a unit still held: take it home"
        sequence:
          - carrying_food
          - selector: [drop_food, {follow_gradient: nest_gradient}, random_walk]
      - random_walk
  exploit:
    selector:
      - label: "carrying: tell everyone a unit has been carried"
        success_is_failure:
          sequence: [carrying_food, {emit_flood: carried}]
      - label: "a beacon of the field: units were carried, none for 150 steps: the food is gone"
        sequence:
          - role_is: beacon
          - hears_signal: nest_gradient
          - signal_nonzero: carried
          - signal_zero_for: {signal: carry_news, steps: 150}
          - lower_flood: found
          - lower_flood: carried
      - subtree: gradient
