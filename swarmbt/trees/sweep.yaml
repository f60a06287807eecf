# One step of the sweeper's line (paper 3.2.1): every robot is a beacon feeling virtual springs
# to the robots it hears; the pullers (the robots with a compass) also feel the clock force that
# drags the line round the nest like the hand of a clock. Robots touching the nest never move.
sequence:
  - set_role: beacon
  - spring_force: {a: 1.0, b: 0.5}
  - failure_is_success:
      sequence:
        - is_puller
        - clock_force: {c: 1.0, period_base: 600, period_per_hop: 300, signal: nest_gradient}
  - move_along_force: {gain: 0.05}
