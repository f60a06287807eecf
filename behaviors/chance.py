"""Chance: a coin flip per robot per tick, from the robot's own counter-based random stream.

The paper needs it where many robots see the same situation at once: "a beacon that hears more than
4 beacons becomes a walker with a 20% chance", so that beacons that all hear each other do not all
leave together and open a hole in the beacon field.
"""

from __future__ import annotations

import numpy as np
from pydantic import Field

from swarmbt.nodes import IndexArray, Node, NodeParams, TickContext, register, verdict


@register
class Chance(Node):
    """SUCCESS with probability ``p`` each time a robot ticks it, FAILURE otherwise.

    The draw is a function of (world seed, step, this node's stream, robot), so it does not depend
    on the executor or on which other robots tick this step.
    """

    name = "chance"
    kind = "condition"
    primary = "p"

    class Params(NodeParams):
        p: float = Field(ge=0.0, le=1.0, description="probability of SUCCESS per tick, 0..1")

    params: Params

    def update(self, ctx: TickContext, idx: IndexArray) -> np.ndarray:
        return verdict(ctx.uniform(self.stream, idx) < self.params.p)
