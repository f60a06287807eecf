# One step of the sweeper's line (paper 3.2.1): every robot is a beacon feeling virtual springs
# F = a*r/r_c - b*r_hat to the robots it hears; the pullers (the robots with a compass) also feel
# the clock force that drags the line round the nest like the hand of a clock, with period
# T = period_base + period_per_hop * (the puller's nest hop count). Robots touching the nest hold
# while they hear at most one other robot at the nest, anchoring the line's root.
#
# The spring is summed over relative-neighbourhood links (a neighbour counts unless some heard
# robot is nearer both to the robot and to it), pullers ignore each other and never block a link:
# the paper's all-neighbour sum keeps 20 robots with a 1 m range in a round clump that the pullers
# either drag whole or tear free of. These numbers make a line of about 3.2 m that turns once in
# about 6000 steps; the reasons for each are in docs/calibration-sweeper.md.
sequence:
  - set_role: beacon
  - line_spring: {a: 2.5, b: 0.25, relative: true, pullers_apart: true}
  - failure_is_success:
      sequence:
        - is_puller
        - clock_force: {c: 0.125, period_base: 1000, period_per_hop: 1000, signal: nest_gradient}
  - move_along_force: {gain: 0.5, nest_signal: nest_gradient, nest_crowd: 1}
