"""Test doubles shared by the behaviour-tree engine tests: a blank tick context, no subtrees."""

from __future__ import annotations

from typing import Any

import numpy as np

from swarmbt.bt.context import Blackboard, Radio, Senses, TickContext
from swarmbt.bt.spec import KeyPath
from swarmbt.errors import ScenarioError
from swarmbt.scenario.model import SwarmSpec


def blank_context(step: int, *, worlds: int = 1, n: int = 1) -> TickContext:
    """A context for ``worlds`` × ``n`` robots that sense nothing and hear nobody."""
    rows = worlds * n
    world_of, local = np.divmod(np.arange(rows), n)
    flags = np.zeros(rows, dtype=bool)
    pair = np.zeros((rows, n))
    return TickContext(
        step=step,
        n=n,
        seeds=np.arange(worlds, dtype=np.uint64),
        world_of=world_of,
        local=local,
        bb=Blackboard(rows),
        senses=Senses(flags, flags.copy(), flags.copy(), np.full(rows, np.nan)),
        radio=Radio.from_matrices(np.zeros((rows, n), dtype=bool), pair, pair.copy(), pair.copy(), pair.copy(), {},
                                  world_of),
        hardware=SwarmSpec(),
        roles=("walker", "beacon"),
    )


def no_subtrees(name: str, path: KeyPath) -> tuple[Any, KeyPath]:
    """A ``resolve`` callback for trees that name no subtree."""
    raise ScenarioError(f"no tree '{name}'", path)
