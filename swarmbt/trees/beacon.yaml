# A beacon of the gradient algorithm (paper 3.1.1): stands still and relays the gradients.
# With more than 4 beacons in earshot it becomes a walker with a 20 % chance each step (the chance
# keeps beacons that all hear each other from leaving together and opening a hole in the field).
# A beacon touching the food is the food gradient's source and stays. A beacon touching the nest
# is the nest gradient's source: it leaves only while it hears another beacon at the nest (a
# neighbour broadcasting nest gradient 1), so the nest keeps an anchor and food can come home.
description: >-
  A beacon of the gradient algorithm (paper 3.1.1): stands still and relays the gradients, and
  becomes a walker when crowded.
params:
  beacon_crowd:
    type: int
    default: 5
    description: beacons a beacon must hear before it may become a walker (the paper's 'more than 4')
  beacon_leave_chance:
    type: float
    default: 0.2
    description: chance each step that a crowded beacon becomes a walker
  nest_anchor:
    type: bool
    default: true
    description: "switch: a beacon touching the nest leaves only while it hears another beacon at the nest; the paper's nest beacons leave like any other"
  food_anchor:
    type: bool
    default: true
    description: "switch: a beacon touching the food never leaves, and a walker that finds food no beacon marks becomes its beacon; the paper has neither rule"
root:
  sequence:
    - role_is: beacon
    - selector:
        - label: "beacon -> walker: more than 4 beacons heard, 20 % a step"
          sequence:
            - hears_role: {role: beacon, at_least: $beacon_crowd}
            - selector: [{inverter: {enabled: $food_anchor}}, {inverter: at_food}]
            - label: "the nest keeps a beacon"
              selector:
                - inverter: at_nest
                - hears_signal: {signal: nest_gradient, at_most: 1}
                - inverter: {enabled: $nest_anchor}
            - chance: $beacon_leave_chance
            - set_role: walker
        - hold_position
