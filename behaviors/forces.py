"""Virtual forces of the sweeper algorithm (the paper, section 3.2.1) and the pullers' sweep clock.

Forces accumulate in ``force_x``/``force_y`` (robot frame, cleared before every decide step) and
``move_along_force`` turns the sum into a motion command, so a tree is a sequence of force nodes
followed by one move: ``sequence: [spring_force, clock_force, move_along_force]``.

**Spring force.** For each neighbour heard at relative position r, F = a·r/r_c − b·r̂ (r_c the
radio range): attractive beyond r* = (b/a)·r_c, repulsive inside it, like a spring of rest length
r*. Summed over neighbours, it spreads a clump into a connected formation.

**Clock force.** The two pullers (robots with a compass) also feel F_c = c·R(θ)·N̂, a force of
size c that starts pointing north and turns anticlockwise like the hand of a clock. θ lives in the
``clock_angle`` key and advances by 2π/T per tick, T = period_base + period_per_hop × the puller's
own hop count to the nest: a longer line (a higher hop count at its tip) turns more slowly, without
any robot knowing the size of the swarm. Advancing θ by 2π/T, rather than computing 2πt/T, keeps
the hand from jumping when T changes. ``clock_angle`` is never wrapped, so it also counts how many
times the line has swept round (``clock_turns_at_least``).
"""

from __future__ import annotations

import numpy as np
from pydantic import Field

from swarmbt.kernels import clock_force
from swarmbt.nodes import (
    GradientRef,
    IndexArray,
    KeySpec,
    Node,
    NodeParams,
    RoleRef,
    TickContext,
    constant,
    register,
    status,
    verdict,
)

from ._conditions import TurnsCondition
from ._util import CLOCK_ANGLE, CLOCK_ANGLE_SPEC, spring


@register
class SpringForce(Node):
    """Add the sweeper's spring force a·r/r_c − b·r̂, summed over heard neighbours; always SUCCESS.

    r is each heard neighbour's position in the robot's own frame and r_c the radio range, so a
    neighbour closer than (b/a)·r_c pushes the robot away and one farther pulls it in. ``roles``
    restricts the sum to neighbours broadcasting one of those roles.
    """

    name = "spring_force"
    kind = "action"

    class Params(NodeParams):
        a: float = Field(default=1.0, ge=0.0, description="attraction per unit of r/r_c (grows with distance)")
        b: float = Field(default=0.5, ge=0.0, description="constant repulsion along r̂")
        roles: list[RoleRef] | None = Field(
            default=None, description="count only neighbours with one of these roles (none: every neighbour)"
        )

    params: Params

    def update(self, ctx: TickContext, idx: IndexArray) -> np.ndarray:
        p = self.params
        heard = ctx.heard(idx)
        links = heard.range > 0  # a neighbour at zero range has no direction
        if p.roles is not None:
            links &= heard.from_role(*(ctx.role_code(role) for role in p.roles))
        fx, fy = spring(ctx, heard, links, p.a, p.b)
        ctx.bb["force_x"][idx] += fx
        ctx.bb["force_y"][idx] += fy
        return constant(status.SUCCESS, len(idx))


@register
class ClockForce(Node):
    """Pullers only: add the clock force c·R(θ)·N̂ and advance θ by 2π/T; SUCCESS, FAILURE for non-pullers.

    A puller is a robot with a compass (its compass reading is not NaN); the compass gives its
    heading anticlockwise from east, which turns north (world +y) into the robot's own frame.
    T = period_base + period_per_hop × the robot's own value of ``signal`` (its hop count to the
    nest). While that value is 0 (the puller knows no way to the nest, so neither the length of
    the line nor where it stands on it) the force still pulls but θ does not advance: the clock
    counts only turns the line can have made. The force uses θ before this tick's advance, so a
    fresh clock pulls due north first.
    """

    name = "clock_force"
    kind = "action"

    class Params(NodeParams):
        c: float = Field(default=0.3, ge=0.0, description="size of the clock force")
        period_base: float = Field(
            default=600.0, gt=0.0, description="steps per turn before the per-hop part (the clock stops at hop count 0)"
        )
        period_per_hop: float = Field(
            default=200.0, ge=0.0, description="extra steps per turn for each hop between puller and nest"
        )
        signal: GradientRef = Field(
            default="nest_gradient", description="gradient whose hop count lengthens the period"
        )
        wait_for_nest: bool = Field(
            default=True, description="the hand stands still at hop count 0 (false: it turns with T = period_base)"
        )

    params: Params

    def blackboard_keys(self) -> dict[str, KeySpec]:
        return {CLOCK_ANGLE: CLOCK_ANGLE_SPEC}

    def update(self, ctx: TickContext, idx: IndexArray) -> np.ndarray:
        p = self.params
        compass = np.asarray(ctx.senses.compass[idx], dtype=np.float64)
        has = ~np.isnan(compass)
        rows = idx[has]
        clock = ctx.bb[CLOCK_ANGLE]
        # the force points at θ + π/2 − heading in the robot's frame; θ moves only at hop count > 0
        fx, fy, theta = clock_force(clock[rows], compass[has], ctx.bb[p.signal][rows], p.c, p.period_base,
                                    p.period_per_hop, p.wait_for_nest)
        ctx.bb["force_x"][rows] += fx
        ctx.bb["force_y"][rows] += fy
        clock[rows] = theta
        return verdict(has)


@register
class ClockTurnsAtLeast(TurnsCondition):
    """SUCCESS once the robot's sweep clock has turned at least ``turns`` full turns since its last reset.

    With the clock force driving the line, this is the paper's "the line has swept the world
    twice" (``clock_turns_at_least: 2``), judged by the pullers from their own clock.
    """

    name = "clock_turns_at_least"
    key = CLOCK_ANGLE
    key_spec = CLOCK_ANGLE_SPEC


@register
class ResetClock(Node):
    """Set the robot's sweep clock back to zero (due north, no turns counted); always SUCCESS."""

    name = "reset_clock"
    kind = "action"

    class Params(NodeParams):
        pass

    def blackboard_keys(self) -> dict[str, KeySpec]:
        return {CLOCK_ANGLE: CLOCK_ANGLE_SPEC}

    def update(self, ctx: TickContext, idx: IndexArray) -> np.ndarray:
        ctx.bb[CLOCK_ANGLE][idx] = 0.0
        return constant(status.SUCCESS, len(idx))
