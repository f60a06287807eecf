# One step of the sweeper's line (paper 3.2.1): every robot is a beacon feeling virtual springs
# F = a*r/r_c - b*r_hat to the robots it hears; the pullers (the robots with a compass) also feel
# the clock force that drags the line round the nest like the hand of a clock, with period
# T = period_base + period_per_hop * (the puller's nest hop count). Robots touching the nest hold
# while they hear at most one other robot at the nest, anchoring the line's root; of three at the
# nest each moves on with a coin flip a step, so they leave one at a time and two stay.
#
# A puller whose line has not moved while its clock turned a whole turn lets go of the springs and
# follows the clock force alone until the line moves again: caught with its line in a knot of
# robots round the nest, the clock force alone is too weak to pull it out against its links.
#
# The spring is summed over relative-neighbourhood links (a neighbour counts unless some heard
# robot is nearer both to the robot and to it), pullers ignore each other and never block a link:
# the paper's all-neighbour sum keeps 20 robots with a 1 m range in a round clump that the pullers
# either drag whole or tear free of. Every constant is chosen in metres, not in radio ranges: a is
# 2.5 per metre of stretch times r_c (3.75 at the shipped 1.5 m), so each link pulls as it did at
# 1 m and the line does not lengthen with the range. These numbers make a line of about 3.2 m that
# turns once in about 4000-5000 steps; the reasons for each are in docs/calibration-sweeper.md.
description: >-
  One step of the sweeper's line (paper 3.2.1): virtual springs between the robots, and for the
  pullers the clock force that drags the line round the nest.
params:
  spring_a:
    type: float
    default: 3.75
    description: spring attraction a, per unit of r/r_c (F = a*r/r_c - b*r_hat); 3.75 at r_c = 1.5 m is a stiffness a/r_c of 2.5 per metre
  spring_b:
    type: float
    default: 0.25
    description: spring repulsion b, constant along r_hat
  clock_c:
    type: float
    default: 0.125
    description: size c of the pullers' clock force
  clock_period_base:
    type: float
    default: 1000
    description: steps per turn of the clock before the per-hop part
  clock_period_per_hop:
    type: float
    default: 1000
    description: extra steps per turn for each hop between puller and nest
  move_gain:
    type: float
    default: 0.5
    description: gain from the summed force to the motion command
  nest_crowd:
    type: int
    default: 1
    description: most other robots at the nest a robot touching the nest hears and still holds
  nest_leave_chance:
    type: float
    default: 0.5
    description: chance a step that each robot of a group one larger than nest_crowd at the nest moves on
  stall_turns:
    type: float
    default: 1
    description: full turns of a puller's clock without its line moving before it lets go of the springs
  relative_springs:
    type: bool
    default: true
    description: "switch: sum the springs over relative-neighbourhood links only; the paper sums over every robot heard"
  pullers_apart:
    type: bool
    default: true
    description: "switch: pullers leave each other out of their springs and block no link; the paper's pullers are ordinary robots of the spring sum"
  line_stalled:
    type: bool
    default: true
    description: "switch: a puller whose line has not moved for stall_turns lets go of the springs; the paper's pullers always feel them"
  nest_coin:
    type: bool
    default: true
    description: "switch: of three robots at the nest each moves on with nest_leave_chance a step; the paper has only 'two robots next to the nest never move' (with it off, all three move on)"
  clock_waits_for_nest:
    type: bool
    default: true
    description: "switch: a puller's clock stands still while it knows no nest gradient (hop count 0); the paper's clock always turns, with T from the puller's nest gradient"
root:
  sequence:
    - set_role: beacon
    - selector:
        - label: "puller whose line stands still: the clock force alone"
          sequence:
            - is_puller
            - failure_is_success: {track_line: nest_gradient}
            - sequence: [{enabled: $line_stalled}, {line_stalled: {turns: $stall_turns}}]
        - line_spring: {a: $spring_a, b: $spring_b, relative: $relative_springs, pullers_apart: $pullers_apart}
    - failure_is_success:
        sequence:
          - is_puller
          - clock_force: {c: $clock_c, period_base: $clock_period_base, period_per_hop: $clock_period_per_hop,
                          signal: nest_gradient, wait_for_nest: $clock_waits_for_nest}
    - move_along_force: {gain: $move_gain, nest_signal: nest_gradient, nest_crowd: $nest_crowd,
                         nest_leave_chance: $nest_leave_chance, leave_by_coin: $nest_coin}
