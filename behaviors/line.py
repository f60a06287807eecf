"""The sweeper's line spring: the paper's virtual spring, felt only from the nearest neighbours.

The paper's law (section 3.2.1) sums F = a·r/r_c − b·r̂ over *every* neighbour heard
(``spring_force``). Summed over all neighbours within a 1 m radio range, 20 robots settle into a
round clump: a robot on the edge of the clump is held by every clump member it hears, while the
chain pulled out by the pullers can carry little more than one link's worth of tension, so the
pullers either drag the whole clump or tear free of it, and no line forms (the measurements are in
``docs/calibration-sweeper.md``).

``line_spring`` is the same law with two optional restrictions, both decided from what the robot
hears:

* ``nearest: k`` -- sum the spring over the ``k`` nearest neighbours heard (ties at the k-th range
  all count). With k = 2 every robot is tied to two others, like a bead on a string, so a clump
  holds each member no harder than a chain link does, and the pullers unravel it into a line.
* ``pullers_apart`` -- pullers leave other pullers out of their own sum, and no robot lets a puller
  block a link. Two pullers tied only to each other would pair up and leave the line together; and
  with a puller blocking, a puller right behind the other would be tied to the line by a link the
  line does not feel back, so the line's tension would be one puller's or both pullers' pull
  depending on how they happened to line up. A puller is told apart by the ``puller`` flag every
  robot broadcasts.

With neither, ``line_spring`` is exactly ``spring_force``.
"""

from __future__ import annotations

import numpy as np
from pydantic import Field

from swarmbt.bt import status
from swarmbt.bt.context import IndexArray, TickContext, all_rows
from swarmbt.bt.node import Node, NodeParams, register

from ._relative import relative_links
from ._util import rows_of, sent, spring_sums

_WHOLE = 0.875  # from this share of the rows, work on every row and keep idx's: four copies cost more


def _whole(idx: IndexArray, rows: int) -> bool:
    """Whether to compute the spring for every row, reading the radio's arrays in place, instead
    of copying out the rows of ``idx``.

    Each row's spring depends on that row's readings alone, so computing rows nobody asked for
    changes nothing for the rest. When nearly every row is ticked (a few robots follow the food
    gradient instead), the rows not asked for cost less than copying four (rows, n) arrays.
    """
    return rows >= 2 and len(idx) >= _WHOLE * rows


@register
class LineSpring(Node):
    """Add the spring a·r/r_c − b·r̂ from the ``nearest`` neighbours heard (all if none); SUCCESS.

    The k nearest are chosen by radio range among the neighbours heard this step (at a non-zero
    range); every neighbour at the k-th smallest range counts, so the choice never depends on the
    order of robots. With ``pullers_apart`` a puller first leaves out the pullers it hears, then
    chooses its nearest among the rest, and pullers never block a relative-neighbourhood link.
    """

    name = "line_spring"
    kind = "action"

    class Params(NodeParams):
        a: float = Field(default=1.0, ge=0.0, description="attraction per unit of r/r_c (grows with distance)")
        b: float = Field(default=0.5, ge=0.0, description="constant repulsion along r̂")
        nearest: int | None = Field(
            default=None, ge=1, description="count only this many nearest neighbours heard (none: all)"
        )
        relative: bool = Field(
            default=False,
            description="count only relative-neighbourhood links: no heard robot is nearer to both ends",
        )
        pullers_apart: bool = Field(
            default=False, description="pullers leave other pullers out of their own spring sum"
        )

    params: Params

    def update(self, ctx: TickContext, idx: IndexArray) -> np.ndarray:
        p = self.params
        total = len(ctx.radio.range)
        every = ctx.is_every_row(idx)
        asked = idx
        if not every and _whole(idx, total):
            idx, every = all_rows(total), True
        r = np.asarray(ctx.radio.range if every else rows_of(ctx.radio.range, idx), dtype=np.float64)
        heard = np.asarray(ctx.radio.heard if every else rows_of(ctx.radio.heard, idx), dtype=bool)
        # heard neighbours at a non-zero range (a neighbour at zero range has no direction, and a
        # robot is at zero range from itself, so this is also `neighbours` without the robot)
        mask = heard & (r > 0)
        blockers = mask.copy()
        if p.pullers_apart:
            not_puller = ~np.asarray(sent(ctx, idx, "puller"), dtype=bool)
            blockers &= not_puller
            me = np.flatnonzero(ctx.bb["puller"][idx])  # the few pullers among the rows
            if len(me):
                mask[me] &= not_puller[me]
        if p.nearest is not None and p.nearest < mask.shape[1]:
            ranked = np.sort(np.where(mask, r, np.inf), axis=1)
            kth = ranked[:, p.nearest - 1 : p.nearest]
            mask &= r <= kth
        rx = np.asarray(ctx.radio.rel_x if every else rows_of(ctx.radio.rel_x, idx), dtype=np.float64)
        ry = np.asarray(ctx.radio.rel_y if every else rows_of(ctx.radio.rel_y, idx), dtype=np.float64)
        if p.relative:
            # j is blocked when some heard k is nearer than j both to the robot and to j.
            mask = relative_links(mask, blockers, r, rx, ry)
        a_rc = np.float64(p.a) / np.float64(ctx.hardware.comm_range)
        fx, fy = spring_sums(mask, r, rx, ry, a_rc, np.float64(p.b))
        if asked is not idx:  # every row was computed: keep the ones asked for
            fx, fy = fx[asked], fy[asked]
        ctx.bb["force_x"][asked] += fx
        ctx.bb["force_y"][asked] += fy
        return np.full(len(asked), status.SUCCESS, dtype=np.int8)
