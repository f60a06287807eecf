# The adaptive algorithm's sweeper phase (paper 3.3.1): the sweeper, plus two messages to the rest
# of the colony. Every robot in this phase floods `sweeping`, so a neighbour still running the
# gradient algorithm joins the sweep as soon as the news reaches it, one hop a step, instead of
# waiting to notice on its own that the walkers are gone (docs/calibration.md: the first robots to
# sweep move into the beacon field and turn beacons back into walkers, which keeps the walker
# gradient alive for the rest). And when a puller's clock has gone round twice and no food
# gradient has stopped it, it floods give_up, which moves every robot that hears it to the
# random-walk phase.
sequence:
  - emit_flood: sweeping
  - selector:
      - label: "puller: swept twice without food -> give up"
        sequence:
          - is_puller
          - clock_turns_at_least: 2
          - emit_flood: give_up
      - subtree: sweeper
