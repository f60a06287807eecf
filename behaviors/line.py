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

from swarmbt.kernels.relative import relative_neighbourhood
from swarmbt.neighbourhood import Heard
from swarmbt.nodes import IndexArray, Node, NodeParams, TickContext, all_rows, read_rows, register, status

from ._util import spring

_WHOLE = 0.875  # from this share of the rows ticked, compute every row and keep those asked for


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
        asked = idx
        rows = len(ctx.world_of)
        if rows >= 2 and len(idx) >= _WHOLE * rows and not ctx.is_every_row(idx):
            # nearly every robot (a few follow the food gradient instead): each robot's spring
            # depends on its own readings alone, and the view of every row reads the pairs in
            # place, where the few rows' view would gather them
            idx = all_rows(rows)
        heard = ctx.heard(idx)
        # neighbours at a non-zero range: one at zero range has no direction
        links = heard.range > 0
        blockers = links.copy()
        if p.pullers_apart:
            not_puller = ~heard.values("puller").astype(bool)
            blockers &= not_puller
            puller = read_rows(ctx.bb["puller"], idx).astype(bool).take(heard.receiver)
            links &= ~puller | not_puller  # a puller leaves out the pullers it hears
        if p.nearest is not None and p.nearest < ctx.n:
            links &= heard.range <= _kth_range(heard, links, p.nearest).take(heard.receiver)
        if p.relative:
            # j is blocked when some heard k is nearer than j both to the robot and to j
            links = relative_neighbourhood(heard.indptr, heard.range, heard.rel_x, heard.rel_y, links, blockers)
        fx, fy = spring(ctx, heard, links, p.a, p.b)
        if asked is not idx:
            fx, fy = fx.take(asked), fy.take(asked)
        ctx.bb["force_x"][asked] += fx
        ctx.bb["force_y"][asked] += fy
        return np.full(len(asked), status.SUCCESS, dtype=np.int8)


def _kth_range(heard: Heard, links: np.ndarray, k: int) -> np.ndarray:
    """Per robot, the ``k``-th smallest range among its ``links`` pairs; inf when it has fewer."""
    ranges = np.where(links, heard.range, np.inf)
    order = np.lexsort((ranges, heard.receiver))  # by robot, then by range
    at = heard.indptr[:-1] + (k - 1)
    has = at < heard.indptr[1:]
    out = np.full(len(heard.rows), np.inf)
    out[has] = ranges.take(order.take(at[has]))
    return out
