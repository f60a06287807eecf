"""Range-and-bearing messages: who heard whom this step, as a list of pairs.

Every robot broadcasts one small message per step (its role bits and signal values, composed at
the end of the previous step); every robot within ``comm_range`` of the sender receives it together
with the sender's range and bearing measured in the receiver's own frame (the E-puck range-and-
bearing board). Each (receiver, sender) link can independently lose the message with probability
``message_loss``. Robots of different worlds never hear each other.

:func:`hear` narrows the pairs in range (:class:`~swarmbt.world.neighbours.Neighbours`) to the links
heard and gives them to nodes as a :class:`~swarmbt.bt.context.Radio`; :func:`add_noise` puts the
``noise`` fault's measurement errors on them. The loss draw of a link is keyed by the world's seed,
the step and the (receiver, sender) ids, so a world hears the same whatever the batch around it.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
from numpy.typing import NDArray

from swarmbt import pmath, rng
from swarmbt.bt.context import Radio
from swarmbt.neighbourhood import Neighbourhood
from swarmbt.world.neighbours import Neighbours
from swarmbt.world.occlusion import Occluded

_LOSS = rng.stream_id("radio/loss")


def hear(
    links: Neighbours,
    *,
    comm_range: float,
    message_loss: float,
    seeds: NDArray[np.uint64],
    step: int,
    messages: Mapping[str, np.ndarray],
    world_of: NDArray[np.intp],
    cos: NDArray[np.float64],
    sin: NDArray[np.float64],
    into: tuple[NDArray[np.intp], int] | None = None,
    silent: NDArray[np.bool_] | None = None,
    occluded: Occluded | None = None,
) -> Radio:
    """Who heard whom this step among the pairs of ``links`` (found with a radius of at least
    ``comm_range``), with range and bearing, for every row.

    ``seeds`` are the seeds of the worlds ``links`` covers. Each link loses its message on the draw
    (world seed, step, ``radio/loss``, receiver id × n + sender id), drawn for the links in range
    only. ``into`` = (worlds, batch) places the links of these worlds among the worlds of a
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
    return Radio(Neighbourhood(heard, messages, np.ravel(cos), np.ravel(sin)), world_of)


_NOISE = rng.stream_id("radio/noise")
_TWO_PI = 2.0 * np.pi


def add_noise(
    radio: Radio,
    *,
    range_sd: float,
    bearing_sd: float,
    seeds: NDArray[np.uint64],
    step: int,
    cos: NDArray[np.float64],
    sin: NDArray[np.float64],
) -> Radio:
    """``radio`` with Gaussian errors on the range and bearing of every link heard.

    The links and messages are ``radio``'s; each link's range, bearing and offsets in the
    receiver's frame are the noisy ones, for every reader. A link's errors are drawn from (world
    seed, step, ``radio/noise``, receiver id × n + sender id), as its loss is, so any batch gives
    the same bits. The heard range is ``max(0, range + range_sd·z₁)``, the bearing ``bearing +
    bearing_sd·z₂`` wrapped into [-π, π), and the offsets in the receiver's frame follow from the
    two. ``seeds`` are the batch's (one per world of ``radio``'s rows); ``cos``/``sin`` each row's
    heading's cosine and sine.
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
    hood = Neighbourhood(noisy, radio.messages, np.ravel(cos), np.ravel(sin), relative=(dist * c, dist * s),
                         bearing=bearing)
    return Radio(hood, radio.world_of)
