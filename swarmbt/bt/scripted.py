"""Scripted test doubles: leaves whose statuses are known in advance and which record their lifecycle.

They are used to check the executors against each other and against hand-worked py_trees
semantics, so they are deliberately *not* in the global registry (a scenario cannot name them by
a short name; ``swarmbt.bt.scripted:Scripted`` still works as an import reference).

* :class:`Scripted` -- its status for a robot's k-th ``update`` call is letter k of a script
  (``S``/``F``/``R``), or, without a script, a hash of (its stream, the row, k). It counts
  ``initialise``, ``update`` and ``terminate`` calls per row and can append every call to a shared
  event log, so that two executors can be compared call by call for every robot.
* :class:`ScriptedSilent` -- the same statuses without ``initialise``/``terminate`` hooks, which
  exercises the executors' paths for nodes that have none.
"""

from __future__ import annotations

from typing import Annotated

import numpy as np
from pydantic import Field

from swarmbt import rng
from swarmbt.bt import status as st
from swarmbt.bt.context import IndexArray, TickContext
from swarmbt.bt.node import Node, NodeParams, Registry

_LETTERS = {"S": st.SUCCESS, "F": st.FAILURE, "R": st.RUNNING}
Script = Annotated[str, Field(pattern=r"^[SFR]*$")]
NonEmptyScript = Annotated[str, Field(pattern=r"^[SFR]+$")]

Event = tuple[int, str, str]  # (row, node position, "initialise" | "update" | "terminate:<STATUS>")


class _ScriptedBase(Node):
    kind = "action"
    primary = "script"

    class Params(NodeParams):
        script: Script = Field(
            default="", description="statuses of successive update calls (S, F, R); empty: hashed"
        )
        scripts: tuple[NonEmptyScript, ...] = Field(
            default=(), description="one script per row (row r uses scripts[r % len]); overrides script"
        )
        cycle: bool = Field(default=True, description="repeat the script; otherwise keep its last letter")
        success: Annotated[float, Field(ge=0, le=1)] = Field(
            default=0.4, description="chance of SUCCESS per hashed call"
        )
        failure: Annotated[float, Field(ge=0, le=1)] = Field(
            default=0.3, description="chance of FAILURE per hashed call (the rest is RUNNING)"
        )

    params: Params

    def __init__(self, params: NodeParams | None = None, *, stream: int = 0, path: str = "") -> None:
        super().__init__(params, stream=stream, path=path)
        self.updates = np.zeros(0, dtype=np.int64)
        self.initialised = np.zeros(0, dtype=np.int64)
        self.terminated = np.zeros((0, 4), dtype=np.int64)  # [row, new_status]
        self.log: list[Event] | None = None

    def _ensure(self, ctx: TickContext) -> None:
        rows = ctx.bb.rows
        if self.updates.shape[0] != rows:
            self.updates = np.zeros(rows, dtype=np.int64)
            self.initialised = np.zeros(rows, dtype=np.int64)
            self.terminated = np.zeros((rows, 4), dtype=np.int64)

    def _record(self, idx: IndexArray, event: str) -> None:
        if self.log is not None:
            self.log.extend((int(r), self.path, event) for r in idx)

    def update(self, ctx: TickContext, idx: IndexArray) -> np.ndarray:
        self._ensure(ctx)
        calls = self.updates[idx]
        self.updates[idx] = calls + 1
        self._record(idx, "update")
        p = self.params
        if p.scripts or p.script:
            out = np.empty(len(idx), dtype=np.int8)
            for i, (row, k) in enumerate(zip(idx.tolist(), calls.tolist(), strict=True)):
                script = p.scripts[row % len(p.scripts)] if p.scripts else p.script
                out[i] = _LETTERS[script[k % len(script) if p.cycle else min(k, len(script) - 1)]]
            return out
        u = rng.uniform(calls.astype(np.uint64), 0, self.stream, idx)
        return np.where(
            u < p.success, st.SUCCESS, np.where(u < p.success + p.failure, st.FAILURE, st.RUNNING)
        ).astype(np.int8)


class Scripted(_ScriptedBase):
    """A scripted leaf that records ``initialise`` and ``terminate`` per row."""

    name = "scripted"

    def initialise(self, ctx: TickContext, idx: IndexArray) -> None:
        self._ensure(ctx)
        self.initialised[idx] += 1
        self._record(idx, "initialise")

    def terminate(self, ctx: TickContext, idx: IndexArray, new_status: int) -> None:
        self._ensure(ctx)
        self.terminated[idx, int(new_status)] += 1
        self._record(idx, f"terminate:{st.NAMES[int(new_status)]}")


class ScriptedSilent(_ScriptedBase):
    """A scripted leaf without lifecycle hooks (only ``update`` is counted)."""

    name = "scripted_silent"


class IsolatedRegistry(Registry):
    """A registry holding only the nodes registered on it: no built-in library, no entry points.

    For checking trees built from test doubles without importing the behaviour library.
    """

    def _ensure_loaded(self) -> None:
        self._loaded_builtin = True


def scripted_registry() -> IsolatedRegistry:
    """An :class:`IsolatedRegistry` with ``scripted`` and ``scripted_silent``."""
    reg = IsolatedRegistry()
    reg.register(Scripted)
    reg.register(ScriptedSilent)
    return reg
