"""Shared pieces of the node library: keys several nodes share, steering and the spring sum.

Every node computes each robot's result from that robot's readings only, and the two executors call
a node with all rows at once or one row at a time. Nodes read what a robot heard through
:mod:`swarmbt.neighbourhood` (``ctx.heard(idx)``): one entry per (receiver, sender) pair. The two
helpers here hand those pairs to a kernel (:mod:`swarmbt.kernels`): :func:`steer_clear` the bodies a
robot touches to :func:`swarmbt.kernels.steering.steer`, :func:`spring` the links it keeps to
:func:`swarmbt.kernels.springs.spring_sums`. The kernels hold the arithmetic and its order; these
only pick the pairs and read and write the robots' keys.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from swarmbt.kernels import springs, steering
from swarmbt.neighbourhood import Heard
from swarmbt.nodes import KeySpec, TickContext, read_rows, write_rows

TWO_PI = np.float64(2.0 * np.pi)

CLOCK_ANGLE = "clock_angle"
CLOCK_ANGLE_SPEC = KeySpec(
    np.float64,
    0.0,
    "radians the puller's sweep clock has turned since it was last reset (never wrapped)",
)


CONTACT_RADII = 3.0
"""Neighbours heard closer than this many body radii (centre to centre) count as touching: the
world will not let a robot drive toward them, so steering must not ask it to."""

SPIN_SPEC = KeySpec(np.int8, 0, "way a blocked robot is turning on the spot (+1 left, -1 right, 0 not)")


def steer_clear(
    ctx: TickContext, heard: Heard, want: np.ndarray, side: np.ndarray, memory: np.ndarray
) -> NDArray[np.float64]:
    """The direction to ask for instead of ``want`` so as not to drive into a touching body.

    ``heard`` is what the robots being steered heard (``ctx.heard(rows)``, one view row per robot,
    in the order of ``want``); ``want`` the preferred direction in each robot's frame; ``side``
    (+1 left, -1 right) the side to try first; ``memory`` the spin column, read and written at the
    robots' rows. Touching bodies are the neighbours heard within ``CONTACT_RADII`` body radii
    (:meth:`Heard.closer`: their bearings are read at those pairs alone) and, when the obstacle
    sensor fires, whatever is straight ahead. The rule -- candidates ``want`` turned by multiples
    of π/8, the first that drives clear, else a turn on the spot the remembered way, else the one
    that closes least -- is :func:`swarmbt.kernels.steering.steer`'s.
    """
    rows = heard.rows
    touching = heard.closer(np.float64(CONTACT_RADII) * np.float64(ctx.hardware.body_radius))
    blocked = read_rows(ctx.senses.obstacle_ahead, rows)
    heading, spin = steering.steer(
        touching.indptr, touching.bearing, blocked, want, side, read_rows(memory, rows), ctx.hardware.max_turn
    )
    write_rows(memory, rows, spin.astype(memory.dtype, copy=False))
    return heading


def spring(
    ctx: TickContext, heard: Heard, links: NDArray[np.bool_], a: float, b: float
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Per robot, the sweeper's spring summed over the pairs of ``heard`` where ``links`` holds:
    the sums of k·rel_x and k·rel_y, k = a/r_c − b/r, r_c the radio range (F = a·r/r_c − b·r̂,
    written as k·r), each robot's terms folded in sender order from +0.0
    (:func:`swarmbt.kernels.springs.spring_sums`)."""
    comm_range = ctx.hardware.comm_range
    return springs.spring_sums(heard.indptr, heard.rel_x, heard.rel_y, heard.range, links, a, b, comm_range)
