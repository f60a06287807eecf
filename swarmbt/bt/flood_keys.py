"""The counters a flood that can be lowered keeps beside its bit, and their sizes.

The node API's part of the bounded version protocol (``docs/trees.md``): ``lower_flood`` declares
these keys, and their presence on the blackboard is what turns the protocol on in the world's
signal stage (:mod:`swarmbt.world.signals`), which reads the same constants from here.
"""

from __future__ import annotations

import numpy as np

from swarmbt.bt.context import KeySpec

EPOCHS = 8
"""Epochs of a flood that can be lowered, counted modulo this (3 bits in a message)."""
MAX_AGE = 63
"""Ages of a flood version are held at this (6 bits in a message): a version older is "old"."""
WINDOW = 7
"""Counts up to this far ahead (modulo ``2 * EPOCHS``) are newer; as far behind, older."""
COUNTS = 2 * EPOCHS


def flood_version_keys(name: str) -> dict[str, KeySpec]:
    """The keys beyond ``<name>`` that a flood that can be lowered keeps (declared by
    ``lower_flood``; their presence on the blackboard is what turns the protocol on)."""
    return {
        f"{name}.epoch": KeySpec(np.int8, 0, f"epoch of flood '{name}' (0..{EPOCHS - 1}, modulo {EPOCHS})", True),
        f"{name}.age": KeySpec(np.int8, MAX_AGE, f"steps since flood '{name}' was last raised or lowered "
                               f"(held at {MAX_AGE})", True),
        f"{name}.heals": KeySpec(np.int8, WINDOW, f"old versions of flood '{name}' this robot may still "
                                 f"take before it next holds a young one"),
    }


__all__ = ["COUNTS", "EPOCHS", "MAX_AGE", "WINDOW", "flood_version_keys"]
