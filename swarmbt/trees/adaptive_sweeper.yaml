# The adaptive algorithm's sweeper phase (paper 3.3.1): the sweeper, plus two messages to the rest
# of the colony. Every robot in this phase floods `sweeping`, so a neighbour still running the
# gradient algorithm joins the sweep as soon as the news reaches it, one hop a step, instead of
# waiting to notice on its own that the walkers are gone (docs/calibration.md: the first robots to
# sweep move into the beacon field and turn beacons back into walkers, which keeps the walker
# gradient alive for the rest). And when a puller has seen the line it stands on turn twice round
# the nest (measured with its compass and the bearing to its neighbour nearer the nest, not read
# off its clock: a line that lags its clock or stands still has not swept), it floods give_up,
# which moves every robot that hears it to the random-walk phase -- unless it hears of food (its
# own food gradient is not 0): the paper's "swept the world twice and still has not found food".
#
# A robot that has heard of no puller (puller_gradient, relayed by every robot) for as long as the
# shortest turn of the clock takes is in a part of the colony that no puller can pull: a robot cut
# off alone, or robots whose pullers were left behind in a beacon field cut off from the nest.
# Without a puller its line can never turn, so it could never sweep nor give up; it walks instead,
# as the walkers do, and rejoins the springs as soon as it hears of a puller again. Food heard of
# comes first: a walking robot that hears the food gradient forages like the rest.
description: >-
  The adaptive algorithm's sweeper phase (paper 3.3.1): the sweeper, flooding 'sweeping' to the
  rest of the colony, and 'give_up' once a puller has seen the line turn give_up_turns times round
  the nest without food; a robot that hears of no puller for lost_steps steps walks until it does.
params:
  give_up_turns:
    type: float
    default: 2
    description: full turns of the line round the nest, as a puller measures it, before it floods give_up
  lost_steps:
    type: int
    default: 1000
    description: steps without hearing of a puller before a robot walks to find the line again
  sweeping_flood:
    type: bool
    default: true
    description: "switch: every robot of the sweeper phase floods 'sweeping' (a gradient robot hearing it switches); the paper's robots switch only on the walker gradient"
  give_up_by_line:
    type: bool
    default: true
    description: "switch: a puller counts the turns of the line it stands on (track_line); with it off it counts its clock's turns, the paper's 'as evaluated by the pullers' read plainly"
  lost_puller_walk:
    type: bool
    default: true
    description: "switch: a robot that hears of no puller for lost_steps random-walks until it does; the paper's sweepers always feel the springs"
root:
  sequence:
    - failure_is_success: {sequence: [{enabled: $sweeping_flood}, {emit_flood: sweeping}]}
    - selector:
        - label: "puller: the line swept twice without food -> give up"
          sequence:
            - is_puller
            - label: "a puller counting the line's turns tracks it (off: the clock counts, tracked or not)"
              selector: [{inverter: {enabled: $give_up_by_line}}, {track_line: nest_gradient}]
            - selector:
                - sequence: [{enabled: $give_up_by_line}, {line_turns_at_least: $give_up_turns}]
                - sequence: [{inverter: {enabled: $give_up_by_line}}, {clock_turns_at_least: $give_up_turns}]
            - label: "and still has not found food (the paper's test): no food gradient heard"
              signal_zero_for: {signal: food_gradient, steps: 1}
            - emit_flood: give_up
        - label: "no puller heard of for a whole shortest turn: walk until one is"
          sequence:
            - sequence: [{enabled: $lost_puller_walk}, {signal_zero_for: {signal: puller_gradient, steps: $lost_steps}}]
            - signal_zero_for: {signal: food_gradient, steps: 1}
            - random_walk
        - subtree: sweeper
