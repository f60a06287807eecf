# A walker of the gradient algorithm (paper 3.1.1): carries food home down the nest gradient,
# goes to the food down the food gradient, and random-walks when it hears neither. With only 1 or 2
# beacons in earshot it becomes a beacon itself, which grows the beacon field outward.
description: >-
  A walker of the gradient algorithm (paper 3.1.1): carries food home down the nest gradient,
  goes to the food down the food gradient, random-walks otherwise, and becomes a beacon at the
  edge of the beacon field.
params:
  walker_join_min:
    type: int
    default: 1
    description: fewest beacons a walker hears when it becomes a beacon (the paper's 'only 1 or 2')
  walker_join_max:
    type: int
    default: 2
    description: most beacons a walker hears when it becomes a beacon
  nest_beacon_chance:
    type: float
    default: 0.2
    description: chance each step that a walker at the nest, hearing no beacon there, becomes one
  walker_join_rule:
    type: bool
    default: true
    description: "switch: a walker joins the beacons only if one of them relays the nest gradient; the paper's walker joins on the count alone"
  nest_beacons:
    type: bool
    default: true
    description: "switch: a walker at the nest that hears no beacon there becomes one (nest_beacon_chance a step); the paper has no such rule (its walkers become beacons on the count alone)"
  food_anchor:
    type: bool
    default: true
    description: "switch: a beacon touching the food never leaves, and a walker that finds food no beacon marks becomes its beacon; the paper has neither rule"
root:
  sequence:
    - role_is: walker
    - selector:
        - label: "carry food home"
          sequence:
            - carrying_food
            - selector:
                - drop_food
                - follow_gradient: nest_gradient
                - random_walk
        - label: "found food nobody marks: stay as its beacon"
          sequence:
            - sequence: [{enabled: $food_anchor}, at_food]
            - inverter: {hears_signal: food_gradient}
            - set_role: beacon
        - pick_up_food
        - label: "walker -> beacon: only 1 or 2 beacons heard, and they know the way to the nest"
          sequence:
            - hears_role: {role: beacon, at_least: $walker_join_min, at_most: $walker_join_max}
            - selector: [{inverter: {enabled: $walker_join_rule}}, {hears_signal: nest_gradient}]
            - set_role: beacon
        - label: "nest beacons: at the nest, no beacon there yet"
          sequence:
            - sequence: [{enabled: $nest_beacons}, at_nest]
            - inverter: {hears_signal: {signal: nest_gradient, at_most: 1}}
            - chance: $nest_beacon_chance
            - set_role: beacon
        - follow_gradient: food_gradient
        - random_walk
