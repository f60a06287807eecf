"""Range-and-bearing messages.

Every robot broadcasts one small message per step (its role bits and signal values, composed at
the end of the previous step); every robot within ``comm_range`` of the sender receives it together
with the sender's range and bearing measured in the receiver's own frame (the E-puck range-and-
bearing board). Each (receiver, sender) link can independently lose the message with probability
``message_loss``. Robots of different worlds never hear each other: the matrices are per world.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from swarmbt import rng
from swarmbt.bt.context import Radio
from swarmbt.world.geometry import Pairwise

_LOSS = rng.stream_id("radio/loss")


def hear(
    pairs: Pairwise,
    *,
    comm_range: float,
    message_loss: float,
    seeds: NDArray[np.uint64],
    step: int,
    messages: dict[str, np.ndarray],
    world_of: NDArray[np.intp],
) -> Radio:
    """Who heard whom this step, with range and bearing, for every row."""
    w, n, _ = pairs.dist.shape
    heard = pairs.dist <= comm_range
    heard &= ~np.eye(n, dtype=bool)[None]
    if message_loss > 0:
        link = (np.arange(n, dtype=np.uint64)[:, None] * np.uint64(n) + np.arange(n, dtype=np.uint64)[None, :])
        u = rng.uniform(seeds[:, None, None], step, _LOSS, link[None, :, :])
        heard &= u >= message_loss
    rows = w * n
    rel_x = pairs.rel_x.reshape(rows, n)
    rel_y = pairs.rel_y.reshape(rows, n)
    return Radio(
        heard=heard.reshape(rows, n),
        range=pairs.dist.reshape(rows, n),
        bearing=np.arctan2(rel_y, rel_x),
        rel_x=rel_x,
        rel_y=rel_y,
        messages=messages,
        world_of=world_of,
    )
