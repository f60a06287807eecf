# Random-walk foraging, the last resort: no beacons, no coordination. Every robot is a walker
# that wanders until it touches the food, then wanders until it touches the nest. The wander is
# diffusive and slow -- a new random turn every step, at a fifth of top speed -- which is what
# makes random walk the paper's poor last resort (about 20 % success beyond 3 m); the reasons and
# measurements are in docs/calibration.md.
sequence:
  - set_role: walker
  - selector:
      - sequence:
          - carrying_food
          - selector:
              - drop_food
              - random_walk: {speed: 0.2, turn_chance: 1.0}
      - pick_up_food
      - random_walk: {speed: 0.2, turn_chance: 1.0}
