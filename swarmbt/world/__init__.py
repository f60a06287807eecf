"""The simulated world: layout, physics, senses, radio, signals, motion and metrics.

Each module is one stage of the step pipeline (docs/architecture.md). They work on columnar arrays
over a whole batch of independent worlds; none of them decides anything for a robot.
"""
