# A beacon of the gradient algorithm (paper 3.1.1): stands still and relays the gradients.
# With more than 4 beacons in earshot it becomes a walker with a 20 % chance each step (the chance
# keeps beacons that all hear each other from leaving together and opening a hole in the field).
# A beacon touching the food is the food gradient's source and stays.
sequence:
  - role_is: beacon
  - selector:
      - label: "beacon -> walker: more than 4 beacons heard, 20 % a step"
        sequence:
          - hears_role: {role: beacon, at_least: 5}
          - inverter: at_food
          - chance: 0.2
          - set_role: walker
      - hold_position
