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

from swarmbt import pmath, rng
from swarmbt.bt.context import Radio
from swarmbt.world.geometry import Pairwise, within
from swarmbt.world.lazy import lazy

_LOSS = rng.stream_id("radio/loss")


class _LazyRadio(Radio):
    """A :class:`Radio` whose ``range``, ``rel_x``, ``rel_y`` and ``bearing`` are computed on first read.

    They are whole (rows, n) arrays -- the bearing an ``arctan2`` over every (receiver, sender)
    pair -- and many trees never read them; deferring them saves that work on the steps where no
    node asks. They are still ordinary attributes to every reader (and may be assigned, as
    :class:`Radio`'s own constructor does).
    """

    def __init__(
        self,
        heard: NDArray[np.bool_],
        pairs: Pairwise,
        messages: dict[str, np.ndarray],
        world_of: NDArray[np.intp],
    ) -> None:
        self._pairs = pairs
        self._shape = heard.shape
        self._range: NDArray[np.float64] | None = None
        self._rel_x: NDArray[np.float64] | None = None
        self._rel_y: NDArray[np.float64] | None = None
        self._bearing: NDArray[np.float64] | None = None
        self.heard = heard
        self.messages = messages
        self.world_of = world_of

    @lazy
    def range(self) -> NDArray[np.float64]:
        return self._pairs.dist.reshape(self._shape)

    @lazy
    def rel_x(self) -> NDArray[np.float64]:
        return self._pairs.rel_x.reshape(self._shape)

    @lazy
    def rel_y(self) -> NDArray[np.float64]:
        return self._pairs.rel_y.reshape(self._shape)

    @lazy
    def bearing(self) -> NDArray[np.float64]:
        return pmath.atan2(self.rel_y, self.rel_x)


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
    heard = within(pairs, comm_range)
    w, n, _ = heard.shape
    heard.reshape(w, n * n)[:, :: n + 1] = False  # nobody hears itself
    if message_loss > 0:
        link = (np.arange(n, dtype=np.uint64)[:, None] * np.uint64(n) + np.arange(n, dtype=np.uint64)[None, :])
        u = rng.uniform(seeds[:, None, None], step, _LOSS, link[None, :, :])
        heard &= u >= message_loss
    return _LazyRadio(heard.reshape(w * n, n), pairs, messages, world_of)
