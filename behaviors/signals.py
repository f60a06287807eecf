"""Signals as conditions and actions: a robot's own gradient value, what it hears, raising and
lowering a flood.

Gradients and floods are updated by the world before the trees tick (docs/architecture.md, step
"signals"); these nodes only read the result, or raise a flood that the world then spreads one hop
per step. A robot's *own* value says how far it is from a source (0 = unknown); what it *hears*
says whether any neighbour that relays the signal knows of one.
"""

from __future__ import annotations

import numpy as np
from pydantic import Field

from swarmbt.kernels import heard_rows
from swarmbt.nodes import (
    EPOCHS,
    FloodRef,
    GradientRef,
    IndexArray,
    KeySpec,
    Node,
    NodeParams,
    SignalRef,
    TickContext,
    constant,
    flood_version_keys,
    read_rows,
    register,
    status,
    verdict,
)


@register
class SignalNonzero(Node):
    """SUCCESS when the robot's own value of ``signal`` is non-zero (a gradient known, a flood raised).

    A gradient value is 0 when the robot knows no path to a source; a flood is raised once the
    robot has received or emitted it.
    """

    name = "signal_nonzero"
    kind = "condition"
    primary = "signal"

    class Params(NodeParams):
        signal: SignalRef = Field(description="a gradient or flood declared under signals:")

    params: Params

    def update(self, ctx: TickContext, idx: IndexArray) -> np.ndarray:
        return verdict(read_rows(ctx.bb[self.params.signal], idx) != 0)


@register
class SignalZeroFor(Node):
    """SUCCESS when the robot's value of gradient ``signal`` has been 0 for at least ``steps`` steps.

    Reads the ``<signal>.zero_for`` counter kept by the world. This is how a robot notices, on its
    own, that a colony-level fact has stopped holding (the paper's "no walkerGradient for several
    time steps in a row").
    """

    name = "signal_zero_for"
    kind = "condition"
    primary = "signal"

    class Params(NodeParams):
        signal: GradientRef = Field(description="a gradient declared under signals:")
        steps: int = Field(default=1, ge=1, description="consecutive steps at 0 needed for SUCCESS")

    params: Params

    @property
    def _counter(self) -> str:
        return f"{self.params.signal}.zero_for"

    def update(self, ctx: TickContext, idx: IndexArray) -> np.ndarray:
        return verdict(ctx.bb[self._counter][idx] >= self.params.steps)


@register
class HearsSignal(Node):
    """SUCCESS when some neighbour heard this step broadcasts a non-zero value of ``signal``
    (at most ``at_most``, when given).

    Only relays broadcast a signal, so this asks "does a neighbour that relays it know of a
    source?" -- e.g. a sweeping robot that hears a food gradient leaves the sweep to fetch food.
    With ``at_most: 1`` it asks whether a neighbour *is* a source: a beacon hearing another beacon
    at the nest (nest gradient 1) knows the nest keeps its anchor if it leaves.
    """

    name = "hears_signal"
    kind = "condition"
    primary = "signal"

    class Params(NodeParams):
        signal: SignalRef = Field(description="a gradient or flood declared under signals:")
        at_most: int | None = Field(
            default=None, ge=1, description="count only values up to this (1: the neighbour is a source)"
        )

    params: Params

    def update(self, ctx: TickContext, idx: IndexArray) -> np.ndarray:
        indptr, values = ctx.heard_values(self.params.signal)
        at_most = -1 if self.params.at_most is None else self.params.at_most  # -1: no bound
        return verdict(heard_rows.any_heard(indptr, values, idx, at_most))


class _FloodAction(Node):
    """What raising and lowering share: one parameter, the flood, checked to be one."""

    kind = "action"
    primary = "signal"

    class Params(NodeParams):
        signal: FloodRef = Field(description="a flood declared under signals:")

    params: Params


@register
class EmitFlood(_FloodAction):
    """Raise flood ``signal`` on this robot; always SUCCESS.

    The robot broadcasts the flood from the end of this step (if its role relays it), and every
    robot that hears it raises it too, so the command crosses the swarm one hop per step.
    """

    name = "emit_flood"

    def update(self, ctx: TickContext, idx: IndexArray) -> np.ndarray:
        name = self.params.signal
        if f"{name}.age" in ctx.bb:  # a flood that can be lowered: a raise is a new version
            raised = ctx.bb[name]
            was = raised[idx]
            age = ctx.bb[f"{name}.age"]
            age[idx] = np.where(was, age[idx], 0)
        ctx.bb[name][idx] = True
        return constant(status.SUCCESS, len(idx))


@register
class LowerFlood(_FloodAction):
    """Lower flood ``signal`` on this robot; always SUCCESS.

    A lowered flood crosses the swarm one hop per step, as a raise does, and every robot that
    takes it holds the flood lowered (``{flood: F}`` turns false, ``signal_nonzero`` fails) until a
    later ``emit_flood`` raises it again. Lowering a flood the robot holds lowered changes nothing.

    A flood that some tree lowers keeps a version on each robot -- an epoch (0-7), the raised bit
    and the age of the version (0-63 steps, held at 63), 10 bits in a message -- and the newest
    version wins: among versions made in the last 63 steps the youngest (of two made at the same
    step, the lowered one), and among older ones the count up to 7 raises and lowers ahead
    (docs/trees.md, "Floods that can be lowered"). So a robot that still holds the old raised copy
    never raises a lowered flood again. Declares ``<signal>.epoch``, ``<signal>.age`` and
    ``<signal>.heals``; floods that no tree lowers keep today's one bit.
    """

    name = "lower_flood"

    def blackboard_keys(self) -> dict[str, KeySpec]:
        return flood_version_keys(self.params.signal)

    def update(self, ctx: TickContext, idx: IndexArray) -> np.ndarray:
        name = self.params.signal
        raised, epoch, age = ctx.bb[name], ctx.bb[f"{name}.epoch"], ctx.bb[f"{name}.age"]
        was = raised[idx]
        epoch[idx] = np.where(was, (epoch[idx].astype(np.int64) % EPOCHS + 1) % EPOCHS, epoch[idx])
        age[idx] = np.where(was, 0, age[idx])
        raised[idx] = False
        return constant(status.SUCCESS, len(idx))
