# Random-walk foraging, the last resort: no beacons, no coordination. Every robot is a walker
# that wanders until it touches the food, then wanders until it touches the nest.
sequence:
  - set_role: walker
  - selector:
      - sequence:
          - carrying_food
          - selector: [drop_food, random_walk]
      - pick_up_food
      - random_walk
