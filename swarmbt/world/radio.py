"""Range-and-bearing messages.

Every robot broadcasts one small message per step (its role bits and signal values, composed at
the end of the previous step); every robot within ``comm_range`` of the sender receives it together
with the sender's range and bearing measured in the receiver's own frame (the E-puck range-and-
bearing board). Each (receiver, sender) link can independently lose the message with probability
``message_loss``. Robots of different worlds never hear each other: the matrices are per world.

Two forms of the same radio. :func:`hear` gives the dense one, (rows, n) matrices over every sender
of each world: the code path of worlds up to :data:`swarmbt.world.neighbours.DENSE_UP_TO` robots.
:func:`hear_pairs` gives :class:`SparseRadio`, the links as a list of pairs
(:class:`~swarmbt.world.neighbours.Neighbours`), whose cost grows with robots × neighbours: the path
of larger worlds. Both lose the same messages (the loss draw of a link is keyed by the world's seed,
the step and the (receiver, sender) ids) and give nodes the same
:class:`~swarmbt.neighbourhood.Neighbourhood`, bit for bit.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from swarmbt import pmath, rng
from swarmbt.bt.context import Radio
from swarmbt.errors import SwarmBTError
from swarmbt.neighbourhood import Neighbourhood
from swarmbt.world.geometry import Pairwise, _LazyPairwise, within
from swarmbt.world.lazy import lazy
from swarmbt.world.neighbours import Neighbours, from_mask
from swarmbt.world.occlusion import Occluded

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

    def _neighbourhood(self) -> Neighbourhood:
        """The links read out of ``heard``, their values from the positions (the geometry's own
        arithmetic: the same bits as the matrices, without computing the matrices)."""
        pairs = self._pairs
        if not isinstance(pairs, _LazyPairwise):  # geometry given whole: read the matrices
            return super()._neighbourhood()
        worlds, n = pairs.x.shape
        links = from_mask(self.heard, pairs.x.reshape(-1), pairs.y.reshape(-1), worlds, n)
        hood = Neighbourhood(links, self.messages, pairs.cos.reshape(-1), pairs.sin.reshape(-1))
        hood.matrices = lambda: (self.range, self.rel_x, self.rel_y)  # computed when first asked for
        return hood


class SparseRadio(Radio):
    """What every robot heard, held as the list of links (:attr:`links`): for large worlds.

    Nodes read it through :attr:`neighbourhood` (``ctx.heard(idx)``). The dense attributes
    ``heard``, ``range``, ``bearing``, ``rel_x`` and ``rel_y`` of :class:`Radio` still work, for
    node code written against them: they are built from the links on first read, NaN (and
    ``heard`` False) at every unheard sender. They are (rows, n) matrices, so beyond
    :data:`DENSE_CELLS` cells they are refused rather than built.
    """

    def __init__(
        self,
        links: Neighbours,
        messages: dict[str, np.ndarray],
        world_of: NDArray[np.intp],
        cos: NDArray[np.float64],
        sin: NDArray[np.float64],
    ) -> None:
        self.links = links
        self.messages = messages
        self.world_of = world_of
        self._cos = cos
        self._sin = sin
        self._heard: NDArray[np.bool_] | None = None
        self._range: NDArray[np.float64] | None = None
        self._rel_x: NDArray[np.float64] | None = None
        self._rel_y: NDArray[np.float64] | None = None
        self._bearing: NDArray[np.float64] | None = None

    def _neighbourhood(self) -> Neighbourhood:
        return Neighbourhood(self.links, self.messages, self._cos, self._sin)

    def _matrix(self, name: str) -> np.ndarray:
        links = self.links
        cells = links.rows * links.n
        if cells > DENSE_CELLS:
            raise SwarmBTError(
                f"ctx.radio.{name} is a (rows, n) matrix, {links.rows:,} × {links.n:,} here, too large to "
                f"build; read what robots heard through ctx.heard(idx) (swarmbt.neighbourhood) instead"
            )
        at = links.receivers * links.n + links.sender_ids
        if name == "heard":
            out = np.zeros(cells, dtype=np.bool_)
            out[at] = True
        else:
            out = np.full(cells, np.nan)
            out[at] = getattr(self.neighbourhood.of(), name)
        return out.reshape(links.rows, links.n)

    @lazy
    def heard(self) -> NDArray[np.bool_]:
        return self._matrix("heard")

    @lazy
    def range(self) -> NDArray[np.float64]:
        return self._matrix("range")

    @lazy
    def rel_x(self) -> NDArray[np.float64]:
        return self._matrix("rel_x")

    @lazy
    def rel_y(self) -> NDArray[np.float64]:
        return self._matrix("rel_y")

    @lazy
    def bearing(self) -> NDArray[np.float64]:
        return self._matrix("bearing")


DENSE_CELLS = 1 << 25
"""Most cells (rows × n) :class:`SparseRadio` builds its dense matrices for: 256 MiB a float
matrix. A 1,000-robot world is 10⁶ cells; a 10,000-robot one, 10⁸, is refused."""


def hear_pairs(
    links: Neighbours,
    *,
    comm_range: float,
    message_loss: float,
    seeds: NDArray[np.uint64],
    step: int,
    messages: dict[str, np.ndarray],
    world_of: NDArray[np.intp],
    cos: NDArray[np.float64],
    sin: NDArray[np.float64],
    into: tuple[NDArray[np.intp], int] | None = None,
    silent: NDArray[np.bool_] | None = None,
    occluded: Occluded | None = None,
) -> SparseRadio:
    """:func:`hear` for the pairs of ``links`` (found with a radius of at least ``comm_range``).

    ``seeds`` are the seeds of the worlds ``links`` covers. Each link loses its message on the same
    draw as in :func:`hear`, (world seed, step, receiver id × n + sender id), drawn for the links in
    range only. ``into`` = (worlds, batch) places the links of these worlds among the worlds of a
    larger batch (:meth:`Neighbours.placed`); ``world_of``, ``cos`` and ``sin`` (each row's
    heading's cosine and sine) are over the rows of that batch. ``silent`` flags, over the rows of
    ``links``, robots that neither send nor hear (a failed radio): every link to or from one is dropped.
    ``occluded`` (``swarm.occlusion``) drops the links an obstacle or a wall blocks, right after the
    range test (:mod:`swarmbt.world.occlusion`).
    """
    heard = links.within(comm_range) if comm_range < links.radius else links
    if occluded is not None and len(heard):
        heard = heard.where(~occluded.blocked(heard))
    if silent is not None and len(heard):
        heard = heard.where(~(silent.take(heard.receivers) | silent.take(heard.senders)))
    if message_loss > 0 and len(heard):
        n = np.uint64(heard.n)
        link = heard.receiver_ids.astype(np.uint64) * n + heard.sender_ids.astype(np.uint64)
        u = rng.uniform(seeds.take(heard.receivers // heard.n), step, _LOSS, link)
        heard = heard.where(u >= message_loss)
    if into is not None:
        heard = heard.placed(*into)
    return SparseRadio(heard, messages, world_of, np.ravel(cos), np.ravel(sin))


def hear(
    pairs: Pairwise,
    *,
    comm_range: float,
    message_loss: float,
    seeds: NDArray[np.uint64],
    step: int,
    messages: dict[str, np.ndarray],
    world_of: NDArray[np.intp],
    silent: NDArray[np.bool_] | None = None,
    occluded: Occluded | None = None,
) -> Radio:
    """Who heard whom this step, with range and bearing, for every row. ``silent`` flags, over the
    rows of ``pairs``, robots that neither send nor hear (a failed radio). ``occluded``: as in
    :func:`hear_pairs`, on the links read out of the matrix (the same test, the same bits)."""
    heard = within(pairs, comm_range)
    w, n, _ = heard.shape
    heard.reshape(w, n * n)[:, :: n + 1] = False  # nobody hears itself
    if occluded is not None:
        occluded.clear(heard)
    if silent is not None:
        s = silent.reshape(w, n)
        heard &= ~(s[:, :, None] | s[:, None, :])
    if message_loss > 0:
        link = (np.arange(n, dtype=np.uint64)[:, None] * np.uint64(n) + np.arange(n, dtype=np.uint64)[None, :])
        u = rng.uniform(seeds[:, None, None], step, _LOSS, link[None, :, :])
        heard &= u >= message_loss
    return _LazyRadio(heard.reshape(w * n, n), pairs, messages, world_of)


_NOISE = rng.stream_id("radio/noise")
_TWO_PI = 2.0 * np.pi


class NoisyRadio(SparseRadio):
    """A radio whose heard ranges and bearings carry measurement errors (the ``noise`` fault).

    The links and messages are the clean radio's; each link's range, bearing and offsets are the
    noisy ones (:func:`add_noise`), for node code reading pairs (``ctx.heard``) and matrices alike.
    """

    def __init__(self, links: Neighbours, messages: dict[str, np.ndarray], world_of: NDArray[np.intp],
                 cos: NDArray[np.float64], sin: NDArray[np.float64], relative: tuple[NDArray[np.float64],
                 NDArray[np.float64]], bearing: NDArray[np.float64]) -> None:
        super().__init__(links, messages, world_of, cos, sin)
        self._relative = relative
        self._noisy_bearing = bearing

    def _neighbourhood(self) -> Neighbourhood:
        return Neighbourhood(self.links, self.messages, self._cos, self._sin, relative=self._relative,
                             bearing=self._noisy_bearing)


def add_noise(
    radio: Radio,
    *,
    range_sd: float,
    bearing_sd: float,
    seeds: NDArray[np.uint64],
    step: int,
    cos: NDArray[np.float64],
    sin: NDArray[np.float64],
) -> NoisyRadio:
    """``radio`` with Gaussian errors on the range and bearing of every link heard.

    A link's errors are drawn from (world seed, step, ``radio/noise``, receiver id × n + sender id),
    as its loss is, so the dense and the sparse radio (and any batch) give the same bits. The heard
    range is ``max(0, range + range_sd·z₁)``, the bearing ``bearing + bearing_sd·z₂`` wrapped into
    [-π, π), and the offsets in the receiver's frame follow from the two. ``seeds`` are the batch's
    (one per world of ``radio``'s rows); ``cos``/``sin`` each row's heading's cosine and sine.
    """
    hood = radio.neighbourhood
    links = hood.links
    bearing = hood.field("bearing")
    n = np.uint64(links.n)
    link = links.receiver_ids.astype(np.uint64) * n + links.sender_ids.astype(np.uint64)
    world = seeds.take(links.receivers // links.n) if links.n else seeds[:0]
    dist = links.dist
    if range_sd > 0:
        dist = np.maximum(dist + range_sd * rng.normal(world, step, _NOISE, link, 0), 0.0)
    if bearing_sd > 0:
        turned = bearing + bearing_sd * rng.normal(world, step, _NOISE, link, 1)
        bearing = turned - _TWO_PI * np.floor((turned + np.pi) / _TWO_PI)
    s, c = pmath.sincos(bearing)
    noisy = Neighbours(links.worlds, links.n, links.radius, links.indptr, links.receivers, links.senders,
                       links.dx, links.dy, dist)
    return NoisyRadio(noisy, radio.messages, radio.world_of, np.ravel(cos), np.ravel(sin),
                      (dist * c, dist * s), bearing)
