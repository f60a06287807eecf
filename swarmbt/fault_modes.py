"""The names of the fault modes: the vocabulary a scenario's ``faults:`` list is checked against
(:mod:`swarmbt.scenario.model`) and the world applies (:mod:`swarmbt.world.faults`).

A module of its own, below both, so that the world can name the modes without importing the format.
"""

ROBOT_FAULTS = ("complete", "motor", "radio", "sensors")
"""Fault modes that strike chosen robots: ``complete`` (stops, goes silent, still occupies space),
``motor`` (stops moving; senses, decides and talks), ``radio`` (neither sends nor hears),
``sensors`` (its proximity senses read nothing)."""
LINK_FAULTS = ("message_loss", "noise")
"""Fault modes that strike every link of a world over a window: ``message_loss`` (each message lost
with probability ``p``, on top of ``swarm.message_loss``) and ``noise`` (Gaussian errors of the
range and bearing of every message heard)."""
FAULT_MODES = ROBOT_FAULTS + LINK_FAULTS
