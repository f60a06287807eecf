"""How far the sweeper's line has turned round the nest, as a puller measures it.

The paper's adaptive colony gives up the sweeper "once the line has swept around the world twice"
(section 3.3.2), as evaluated by the pullers. A puller's own clock says how far the *force* has
turned, not the line: a line that lags behind its clock, or one stopped by food or by the wall,
would be counted as having swept what it never reached. So a puller measures the line itself,
with what it has: its compass and where it hears the neighbours that are nearer the nest on the
line (those holding a non-zero nest hop count less than its own). The line's direction is the
world angle from their centroid to the puller; the puller adds up the wrapped change of that
angle from step to step. The centroid, not one chosen neighbour, because which single neighbour
is nearest or least changes from step to step and would swing the reading by a large angle;
the centroid of the robots behind the puller moves smoothly as one joins or leaves it. Measurement noise does not
accumulate (the sum of wrapped differences telescopes to the net change of the angle), only turns
do -- as long as no single change is mistaken by a whole turn. A change larger than ``max_jump``
cannot be the line turning (it turns a few thousandths of a radian a step): it is the
neighbour measured against having changed, typically while the line forms in the clump round the
nest, where a jump of nearly π read the wrong way round would count a whole turn never made.
Such a step is not counted, and the measurement starts afresh from there.

* :class:`TrackLine` -- measure, and add the change since the last measurement to ``line_angle``;
* :class:`LineTurnsAtLeast` -- SUCCESS once ``line_angle`` is at least ``turns`` full turns.
* :class:`LineStalled` -- SUCCESS while the puller's clock has turned ``turns`` full turns since
  the line last moved: a line caught in a knot round the nest, which its pullers must pull free.
"""

from __future__ import annotations

import numpy as np
from pydantic import Field

from swarmbt.kernels import line_track
from swarmbt.nodes import (
    GradientRef,
    IndexArray,
    KeySpec,
    Node,
    NodeParams,
    TickContext,
    read_rows,
    register,
    verdict,
    write_rows,
)

from ._conditions import TurnsCondition
from ._util import CLOCK_ANGLE, CLOCK_ANGLE_SPEC, TWO_PI

LINE_ANGLE = "line_angle"
LINE_ANGLE_SPEC = KeySpec(
    np.float64,
    0.0,
    "radians the sweeper's line has turned anticlockwise round the nest, as this puller measured it (never wrapped)",
)
LINE_DIRECTION = "line_direction"
LINE_DIRECTION_SPEC = KeySpec(
    np.float64,
    np.nan,
    "world angle of the line at this puller when last measured (NaN: not measured since it last lost the line)",
)


@register
class TrackLine(Node):
    """Pullers: measure the line's direction and add its change to ``line_angle``; SUCCESS if measured.

    The direction is the world angle (compass heading + the bearing of the summed offsets + π)
    from the centroid of the heard neighbours holding a non-zero value of ``signal`` less than the
    robot's own to the robot itself (offsets summed in ascending sender order, so every executor
    and machine gets the same bits). FAILURE, with nothing added, for a robot without a compass, one that knows no
    value of ``signal`` itself or hears no smaller one; the next measurement after such a gap
    starts afresh (the turn made during the gap is not counted), as it does after a change of more
    than ``max_jump``.
    """

    name = "track_line"
    kind = "action"
    primary = "signal"

    class Params(NodeParams):
        signal: GradientRef = Field(
            default="nest_gradient", description="gradient whose least heard value marks the way down the line"
        )
        max_jump: float = Field(
            default=float(np.pi / 4),
            gt=0.0,
            le=float(np.pi),
            description="radians: a larger change in one step is a new reference, not a turn",
        )

    params: Params

    def blackboard_keys(self) -> dict[str, KeySpec]:
        return {LINE_ANGLE: LINE_ANGLE_SPEC, LINE_DIRECTION: LINE_DIRECTION_SPEC}

    def update(self, ctx: TickContext, idx: IndexArray) -> np.ndarray:
        signal = self.params.signal
        indptr, values = ctx.heard_values(signal)
        last, angle = ctx.bb[LINE_DIRECTION], ctx.bb[LINE_ANGLE]
        ok, last_next, angle_next = line_track.track_line(
            indptr, values, ctx.heard_field("rel_x"), ctx.heard_field("rel_y"), idx, read_rows(ctx.bb[signal], idx),
            read_rows(ctx.senses.compass, idx), read_rows(last, idx), read_rows(angle, idx), self.params.max_jump,
        )
        write_rows(last, idx, last_next)
        write_rows(angle, idx, angle_next)
        return verdict(ok)


@register
class LineTurnsAtLeast(TurnsCondition):
    """SUCCESS once the line has turned at least ``turns`` full turns round the nest (``track_line``).

    ``line_turns_at_least: 2`` after ``track_line`` is the paper's "the line has swept the world
    twice", judged by a puller from the line it stands on.
    """

    name = "line_turns_at_least"
    key = LINE_ANGLE
    key_spec = LINE_ANGLE_SPEC


STALL_CLOCK = "stall_clock"
STALL_CLOCK_SPEC = KeySpec(np.float64, 0.0, "clock_angle when this puller last saw its line turn by `progress`")
STALL_LINE = "stall_line"
STALL_LINE_SPEC = KeySpec(np.float64, 0.0, "line_angle when this puller last saw its line turn by `progress`")


@register
class LineStalled(Node):
    """Pullers: SUCCESS while the clock has turned ``turns`` full turns since the line last moved.

    The line has moved when ``line_angle`` (``track_line``) differs by ``progress`` radians or
    more from its value at the last mark; the robot then marks both angles afresh.
    """

    name = "line_stalled"
    kind = "condition"
    primary = "turns"

    class Params(NodeParams):
        turns: float = Field(default=1.0, gt=0.0, description="full turns of the clock without the line moving")
        progress: float = Field(
            default=float(np.pi / 8), gt=0.0, description="radians the line must turn to count as moving"
        )

    params: Params

    def blackboard_keys(self) -> dict[str, KeySpec]:
        return {
            CLOCK_ANGLE: CLOCK_ANGLE_SPEC,
            LINE_ANGLE: LINE_ANGLE_SPEC,
            STALL_CLOCK: STALL_CLOCK_SPEC,
            STALL_LINE: STALL_LINE_SPEC,
        }

    def update(self, ctx: TickContext, idx: IndexArray) -> np.ndarray:
        clock = ctx.bb[CLOCK_ANGLE][idx]  # float64 keys: the rows' own copies
        line = ctx.bb[LINE_ANGLE][idx]
        mark_clock, mark_line = ctx.bb[STALL_CLOCK], ctx.bb[STALL_LINE]
        moved = np.abs(line - mark_line[idx]) >= np.float64(self.params.progress)
        mark_clock[idx[moved]] = clock[moved]
        mark_line[idx[moved]] = line[moved]
        return verdict(clock - mark_clock[idx] >= np.float64(self.params.turns) * TWO_PI)


__all__ = ["LINE_ANGLE", "LINE_DIRECTION", "LineStalled", "LineTurnsAtLeast", "TrackLine"]
