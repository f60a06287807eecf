"""The behaviour-node library: every built-in condition and action, registered by name.

Importing this package registers each node in :data:`swarmbt.bt.node.REGISTRY` (the registry
imports it on first use). Modules group nodes by what they are about:

* :mod:`.roles` -- ``role_is``, ``hears_role``, ``set_role``, ``is_puller``
* :mod:`.senses` -- ``at_nest``, ``at_food``, ``obstacle_ahead``
* :mod:`.food` -- ``carrying_food``, ``pick_up_food``, ``drop_food``
* :mod:`.signals` -- ``signal_nonzero``, ``signal_zero_for``, ``hears_signal``, ``emit_flood``
* :mod:`.chance` -- ``chance``
* :mod:`.phases` -- ``phase_is``, ``steps_in_phase_at_least``
* :mod:`.motion` -- ``hold_position``, ``random_walk``, ``follow_gradient``, ``move_along_force``
* :mod:`.forces` -- ``spring_force``, ``clock_force``, ``clock_turns_at_least``, ``reset_clock``
* :mod:`.line` -- ``line_spring``
* :mod:`.line_turns` -- ``track_line``, ``line_turns_at_least``
* :mod:`.switch` -- ``enabled`` (a tree parameter that turns an addition to the paper on or off)

``docs/behaviors.md`` documents every node and shows how to write and test your own.
"""

from __future__ import annotations

from . import chance, food, forces, line, line_turns, motion, phases, roles, senses, signals, switch

__all__ = ["chance", "food", "forces", "line", "line_turns", "motion", "phases", "roles", "senses", "signals", "switch"]
