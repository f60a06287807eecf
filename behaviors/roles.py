"""Roles: which job a robot does (walker, beacon, ...) and how many neighbours do which job.

The gradient algorithm's individual-level switches (the paper, section 3.1.1) are built from these:
a beacon that hears more than 4 beacons becomes a walker with a 20% chance
(``hears_role: {role: beacon, at_least: 5}`` + ``chance: 0.2`` + ``set_role: walker``), and a walker
that hears only 1 or 2 beacons becomes a beacon
(``hears_role: {role: beacon, at_least: 1, at_most: 2}`` + ``set_role: beacon``).
A robot's role travels in its message, so a neighbour's role is something it *hears*.
"""

from __future__ import annotations

import numpy as np
from pydantic import Field

from swarmbt.kernels import heard_rows
from swarmbt.nodes import (
    IndexArray,
    Node,
    NodeParams,
    RoleRef,
    ScenarioError,
    TickContext,
    WorldInfo,
    constant,
    read_rows,
    register,
    status,
    verdict,
    write_rows,
)

from ._conditions import FlagCondition


@register
class RoleIs(Node):
    """SUCCESS for robots whose own role is ``role``, FAILURE for the others.

    Use it to give each role its own branch of a tree (``sequence: [role_is: beacon, ...]``).
    """

    name = "role_is"
    kind = "condition"
    primary = "role"

    class Params(NodeParams):
        role: RoleRef = Field(description="role name, one of swarm.roles (e.g. walker, beacon)")

    params: Params

    def update(self, ctx: TickContext, idx: IndexArray) -> np.ndarray:
        return verdict(read_rows(ctx.bb["role"], idx) == ctx.role_code(self.params.role))


@register
class HearsRole(Node):
    """SUCCESS when the number of heard neighbours with role ``role`` lies in [at_least, at_most].

    Counts the senders whose message this robot received this step (lost messages do not count;
    the robot never counts itself). ``at_most`` left out means no upper bound. The paper's
    thresholds: ``at_least: 5`` for "more than 4 beacons", ``at_least: 1, at_most: 2`` for
    "only 1 or 2 beacons".
    """

    name = "hears_role"
    kind = "condition"
    primary = "role"

    class Params(NodeParams):
        role: RoleRef = Field(description="role to count among the heard neighbours")
        at_least: int = Field(default=0, ge=0, description="fewest such neighbours for SUCCESS")
        at_most: int | None = Field(
            default=None, ge=0, description="most such neighbours for SUCCESS (none: no upper bound)"
        )

    params: Params

    def setup(self, world: WorldInfo) -> None:
        p = self.params
        if p.at_most is not None and p.at_most < p.at_least:
            raise ScenarioError(f"at_most ({p.at_most}) is below at_least ({p.at_least})", ("at_most",))

    def count(self, ctx: TickContext, idx: IndexArray) -> np.ndarray:
        """How many neighbours with the role each robot of ``idx`` heard this step."""
        indptr, roles = ctx.heard_values("role")
        return heard_rows.count_heard(indptr, roles, idx, ctx.role_code(self.params.role))

    def update(self, ctx: TickContext, idx: IndexArray) -> np.ndarray:
        p = self.params
        count = self.count(ctx, idx)
        if p.at_most is None:
            return verdict(count >= p.at_least)
        if p.at_least == 0:
            return verdict(count <= p.at_most)
        return verdict((count >= p.at_least) & (count <= p.at_most))


@register
class SetRole(Node):
    """Take on role ``role`` (become a beacon, become a walker); always SUCCESS.

    The new role is broadcast from the end of this step, so neighbours hear it next step.
    """

    name = "set_role"
    kind = "action"
    primary = "role"

    class Params(NodeParams):
        role: RoleRef = Field(description="role to take on, one of swarm.roles")

    params: Params

    def update(self, ctx: TickContext, idx: IndexArray) -> np.ndarray:
        write_rows(ctx.bb["role"], idx, ctx.role_code(self.params.role))
        return constant(status.SUCCESS, len(idx))


@register
class IsPuller(FlagCondition):
    """SUCCESS for the sweeper's pullers (the robots built with a compass), FAILURE for the others."""

    name = "is_puller"
    key = "puller"
