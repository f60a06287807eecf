# The adaptive algorithm's sweeper phase (paper 3.3.1): the sweeper, plus the pullers' verdict --
# when a puller's clock has gone round twice and no food gradient has stopped it, it floods
# give_up, which moves every robot that hears it to the random-walk phase.
selector:
  - label: "puller: swept twice without food -> give up"
    sequence:
      - is_puller
      - clock_turns_at_least: 2
      - emit_flood: give_up
  - subtree: sweeper
