"""The colony-level phase as a condition: which algorithm this robot runs, and for how long.

Phases are switched by the scenario's switch rules, not by trees; these conditions let a tree that
is shared between phases behave differently in each, or wait before acting in a new phase.
"""

from __future__ import annotations

import numpy as np
from pydantic import Field

from swarmbt.nodes import (
    IndexArray,
    Node,
    NodeParams,
    PhaseRef,
    SwarmBTError,
    TickContext,
    WorldInfo,
    register,
    verdict,
)


@register
class PhaseIs(Node):
    """SUCCESS for robots whose current phase is ``phase``, FAILURE for the others.

    The phase name is checked and resolved to its code when the scenario loads (a ``PhaseRef``, then
    ``setup``), so a misspelt phase is an error in the scenario file rather than a condition that is
    never true.
    """

    name = "phase_is"
    kind = "condition"
    primary = "phase"

    class Params(NodeParams):
        phase: PhaseRef = Field(description="phase name, one of the scenario's phases")

    params: Params
    _code: int | None = None

    def setup(self, world: WorldInfo) -> None:
        self._code = world.phases.index(self.params.phase)

    def update(self, ctx: TickContext, idx: IndexArray) -> np.ndarray:
        if self._code is None:
            raise SwarmBTError(f"phase_is at '{self.path}' ticked before setup() resolved its phase")
        return verdict(ctx.bb["phase"][idx] == self._code)


@register
class StepsInPhaseAtLeast(Node):
    """SUCCESS once the robot has been in its current phase for at least ``steps`` steps.

    Reads the ``phase_since`` key (the step at which the robot entered its phase), so the count
    restarts at every switch.
    """

    name = "steps_in_phase_at_least"
    kind = "condition"
    primary = "steps"

    class Params(NodeParams):
        steps: int = Field(ge=0, description="steps since entering the current phase needed for SUCCESS")

    params: Params

    def update(self, ctx: TickContext, idx: IndexArray) -> np.ndarray:
        since = ctx.bb["phase_since"][idx].astype(np.int64)
        return verdict(np.int64(ctx.step) - since >= self.params.steps)
