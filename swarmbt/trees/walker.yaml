# A walker of the gradient algorithm (paper 3.1.1): carries food home down the nest gradient,
# goes to the food down the food gradient, and random-walks when it hears neither. With only 1 or 2
# beacons in earshot it becomes a beacon itself, which grows the beacon field outward.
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
          - at_food
          - inverter: {hears_signal: food_gradient}
          - set_role: beacon
      - pick_up_food
      - label: "walker -> beacon: only 1 or 2 beacons heard, and they know the way to the nest"
        sequence:
          - hears_role: {role: beacon, at_least: 1, at_most: 2}
          - hears_signal: nest_gradient
          - set_role: beacon
      - label: "nest beacons: at the nest, no beacon there yet"
        sequence:
          - at_nest
          - inverter: {hears_signal: {signal: nest_gradient, at_most: 1}}
          - chance: 0.2
          - set_role: beacon
      - follow_gradient: food_gradient
      - random_walk
