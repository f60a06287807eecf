"""Small doubles for testing the world stages without behaviour trees."""

from __future__ import annotations

from typing import Any

import numpy as np

from swarmbt.bt import status
from swarmbt.bt.context import KeySpec, TickContext
from swarmbt.scenario.model import Scenario


class ScriptRunner:
    """A tree stand-in: calls ``act(ctx, idx)`` each tick and reports RUNNING."""

    def __init__(self, act: Any) -> None:
        self.act = act
        self.halted: list[np.ndarray] = []

    def blackboard_keys(self) -> dict[str, KeySpec]:
        return {}

    def tick(self, ctx: TickContext, idx: np.ndarray) -> np.ndarray:
        if self.act is not None:
            self.act(ctx, idx)
        return np.full(len(idx), status.RUNNING, dtype=np.int8)

    def halt(self, ctx: TickContext, idx: np.ndarray) -> None:
        self.halted.append(idx.copy())


def factory(act: Any) -> Any:
    """A runner factory for :class:`swarmbt.sim.Simulation` whose every tree is ``act``."""

    def make(kind: str, spec: Any, *, rows: int, tree_name: str, world: Any) -> ScriptRunner:
        return ScriptRunner(act)

    return make


def scenario(**overrides: Any) -> Scenario:
    """A one-phase scenario with a nest gradient; ``overrides`` replace top-level sections."""
    data: dict[str, Any] = {
        "name": "test",
        "steps": 100,
        "signals": {"nest_gradient": {"gradient": {"source": "at_nest"}}},
        "phases": {"initial": "only", "only": {"tree": "t"}},
    }
    for key, value in overrides.items():
        if isinstance(value, dict) and isinstance(data.get(key), dict):
            data[key] = {**data[key], **value}
        else:
            data[key] = value
    return Scenario.model_validate(data)


def wander(ctx: TickContext, idx: np.ndarray) -> None:
    """Top speed in a heading that changes at random: a crowd that never avoids anything."""
    a = (ctx.uniform(11, idx) - 0.5) * 2.0 * np.pi
    v = ctx.hardware.max_speed
    ctx.set_motion(idx, v * np.cos(a), v * np.sin(a))
