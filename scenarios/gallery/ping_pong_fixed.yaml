name: ping_pong_fixed
description: >-
  tests/scenarios/ping_pong.yaml made to work: gradient first, search when no walker has been heard
  of for 20 steps, gradient again on the news 'found'. There the news was held for ever, so once
  the walkers were gone robots switched every step. Here the gradient tree lowers 'found' as it
  leaves for search, so only a fresh find brings the colony back; each phase runs a while before
  it may be left (in_phase_for 200 in gradient, 100 steps in search before a find counts), and
  searching beacons away from the nest become walkers again, which breaks the all-beacon field
  that made the walkers disappear
extends: ../include/paper.yaml
steps: 2000
signals:
  found: {flood: {}}
  walker_gradient: {gradient: {source: hears_walker, relay: beacon, max_hops: 8}}
phases:
  initial: gradient
  gradient:
    tree: gradient_taking_news
    switch:
      - {to: search, when: {all: [{signal: walker_gradient, zero_for: 20}, {in_phase_for: 200}]}}
  search:
    tree: search
    switch:
      - {to: gradient, when: {flood: found}}
trees:
  gradient_taking_news:
    selector:
      - label: "leaving for search: take the news back"
        sequence:
          - steps_in_phase_at_least: 200
          - signal_zero_for: {signal: walker_gradient, steps: 20}
          - lower_flood: found
      - subtree: gradient
  search:
    selector:
      - label: "a find after 100 steps of search is news: tell everyone"
        sequence: [{steps_in_phase_at_least: 100}, at_food, {emit_flood: found}]
      - label: "beacons: the nest's stay, the others become walkers a few at a time"
        sequence:
          - role_is: beacon
          - selector:
              - sequence:
                  - inverter: at_nest
                  - inverter: {hears_signal: {signal: nest_gradient, at_most: 1}}
                  - chance: 0.02
                  - set_role: walker
              - hold_position
      - random_walk
