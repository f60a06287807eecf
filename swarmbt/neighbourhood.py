"""What each robot heard this step, pair by pair: the neighbourhood API for node authors.

A node is ticked for some robots (rows ``idx`` of the batch) and may use only what they sensed and
heard. :meth:`Neighbourhood.of` gives it that as a :class:`Heard`: one entry per (receiver, sender)
pair, receivers in the order of ``idx``, each receiver's senders by ascending row, with per pair

* ``sender`` (global row) and ``sender_id`` (index within its world), ``receiver`` (position in
  ``idx``);
* ``range``, ``bearing`` (radians anticlockwise from the receiver's heading), ``rel_x``/``rel_y``
  (the sender in the receiver's frame: x ahead, y to the left);
* ``values(key)``, what the sender broadcast for ``key``;

and the reductions nodes keep needing, one value per receiving robot: :meth:`Heard.count` (by a
mask of pairs, by role with :meth:`Heard.count_role`, by a broadcast value with
:meth:`Heard.count_sent`), :meth:`Heard.any`,
:meth:`Heard.least_nonzero` (a gradient's least hop count heard, and which sender sent it),
:meth:`Heard.nearest`, and :meth:`Heard.sum` of per-pair terms (vectors: give x and y together).
Every reduction costs time in proportion to the pairs, never to robots × robots, and a robot's
result depends on its own pairs only: the same bits whether it is ticked alone or with the batch.

A node that follows a gradient, written on it (``hood`` is the step's :class:`Neighbourhood`)::

    heard = hood.of(idx)
    hops, pair = heard.least_nonzero("nest_gradient")
    found = pair >= 0
    bearing = heard.pick(pair, heard.bearing)       # toward the chosen sender, NaN where none

**One order, defined on the pairs.** A receiver's pairs are in ascending sender row, and every
reduction is defined in that order (:mod:`swarmbt.kernels.reductions`, which computes them):

* ties: :meth:`~Heard.least_nonzero` takes the least value above zero, then the nearest sender
  holding it, then the lowest sender id -- ``follow_gradient``'s choice; :meth:`~Heard.nearest`
  the nearest sender, then the lowest id;
* sums: :meth:`~Heard.sum` is the sequential left fold of a receiver's terms in sender order,
  from +0.0 (``acc = 0.0; for t in terms: acc += t``); a robot that heard nobody sums to +0.0.
  The order depends on nothing but the receiver's own pairs, so a sum is the same however the rows
  are batched, and on every machine.

**What a step keeps.** The simulation builds one :class:`Neighbourhood` a step, after the radio
stage, and every node ticked in the step reads it. It keeps what several nodes ask alike -- the
messages gathered per pair, the counts of a role and a signal's least value heard, for every robot
at once -- and computes a bearing only at the pairs read, once. A robot's result depends on its own
pairs alone, so computing it with the others, or keeping it, changes no bit; a message composed
anew is gathered anew.

Why a separate module, and why pairs: with the dense (rows, n) masks every node re-derived who it
heard by hand, and at 1,000 to 10,000 robots those matrices cost most of a step (issue 12 measured
the whole step at 10 to 46 times pymunk's own at 1,000 robots).
"""

from __future__ import annotations

from collections.abc import Mapping
from functools import cached_property
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from swarmbt.kernels import pmath as kernel_math
from swarmbt.kernels import reductions
from swarmbt.pairs import Neighbours

IntArray = NDArray[np.intp]
F64 = NDArray[np.float64]

NONE = reductions.NONE
"""The pair index :meth:`Heard.least_nonzero` and :meth:`Heard.nearest` give a robot that heard no
matching sender."""


class Neighbourhood:
    """Who heard whom this step, for every robot of a batch; :meth:`of` a node's rows.

    Built once a step, after the radio stage, and read by every node ticked that step.
    ``links`` are the pairs that heard each other (within radio range, messages not lost),
    ``messages[key]`` what every robot broadcast, (worlds, n), and ``cos``/``sin`` the receivers'
    headings' cosines and sines, one per row, from which the offsets are turned into each
    receiver's frame. Per-pair arrays that need work (offsets in the receiver's frame, bearings)
    are computed on first use, once for the whole batch, and shared by every node's view.
    """

    def __init__(
        self,
        links: Neighbours,
        messages: Mapping[str, np.ndarray],
        cos: F64 | None = None,
        sin: F64 | None = None,
        *,
        relative: tuple[F64, F64] | None = None,
        bearing: F64 | None = None,
    ) -> None:
        self.links = links
        self.messages = messages
        self._cos = None if cos is None else np.ravel(cos)
        self._sin = None if sin is None else np.ravel(sin)
        self._given: dict[str, F64] = {}  # per-pair fields given outright (a hand-made radio)
        if relative is not None:
            self._given["rel_x"], self._given["rel_y"] = relative
        if bearing is not None:
            self._given["bearing"] = bearing
        self._memo: dict[str, tuple[F64, NDArray[np.bool_]]] = {}
        self._sent: dict[str, tuple[Any, np.ndarray]] = {}
        self._rows_done: dict[tuple[Any, ...], tuple[Any, Any]] = {}
        self._closer: dict[float, Neighbourhood] = {}
        self._every_seen: IntArray | None = None  # a read-only "every row" index already checked

    @classmethod
    def from_matrices(
        cls,
        heard: NDArray[np.bool_],
        range: F64,
        rel_x: F64,
        rel_y: F64,
        bearing: F64,
        messages: Mapping[str, np.ndarray],
    ) -> Neighbourhood:
        """The neighbourhood of a radio given as (rows, n) matrices (``swarmbt.bt.context.Radio``:
        one column per sender of the receiver's world), its values read from the matrices at the
        links. A row's own column is never a link, whatever ``heard`` says there.

        For radios made by hand, such as :class:`swarmbt.testing.NodeHarness`'s, whose links may
        carry any range and bearing: the world-frame offsets are unknown, and ``links.dx``/``dy``
        are NaN. The simulation's radios build theirs from the positions.
        """
        rows, n = heard.shape
        flat = np.flatnonzero(heard)
        receivers, j = np.divmod(flat, n) if n else (flat, flat)
        if n:
            keep = j != receivers % n
            if not keep.all():
                flat, receivers, j = flat[keep], receivers[keep], j[keep]
        senders = receivers - receivers % n + j if n else receivers
        counts = np.bincount(receivers, minlength=rows)
        indptr = np.zeros(rows + 1, dtype=np.intp)
        np.cumsum(counts, out=indptr[1:])
        unknown = np.full(len(flat), np.nan)
        dist = np.ravel(range).take(flat).astype(np.float64)
        links = Neighbours(rows // n if n else 0, n, np.inf, indptr, receivers, senders, unknown, unknown, dist)
        relative = (np.ravel(rel_x).take(flat).astype(np.float64), np.ravel(rel_y).take(flat).astype(np.float64))
        return cls(links, messages, relative=relative, bearing=np.ravel(bearing).take(flat).astype(np.float64))

    @property
    def rows(self) -> int:
        """Number of robot rows of the batch."""
        return self.links.rows

    @cached_property
    def _sender_ids(self) -> IntArray:
        return self.links.sender_ids

    def field(self, name: str, pairs: IntArray | None = None) -> F64:
        """A derived per-pair value -- ``rel_x``, ``rel_y`` or ``bearing`` -- of the batch's pairs
        ``pairs`` (positions in :attr:`links`; all of them when ``None``).

        Each pair's value is computed the first time any view asks for it and kept for the step:
        the bearing is an ``atan2`` (tens of nanoseconds a pair), and most nodes want it at a few
        pairs only (the neighbour a robot steers toward, the bodies it touches), so a step costs
        what its nodes read, not every pair of a crowd -- and a value asked for again, by another
        node or another tick, costs a lookup. The values do not depend on which pairs are asked for
        together: each is the same elementwise arithmetic on its own pair.
        """
        given = self._given.get(name)
        if given is not None:
            return given if pairs is None else given.take(pairs)
        if name not in ("rel_x", "rel_y", "bearing"):
            raise ValueError(f"unknown per-pair field {name!r} (rel_x, rel_y, bearing)")
        memo = self._memo.get(name)
        if pairs is None and (memo is None or 2 * np.count_nonzero(memo[1]) < len(memo[1])):
            # every pair, none or few of them known: all afresh, without indexing (the known ones
            # come out the same bits)
            values = self._compute(name, None)
            self._memo[name] = (values, np.ones(len(self.links), dtype=np.bool_))
            return values
        if memo is None:
            memo = self._memo[name] = (np.empty(len(self.links)), np.zeros(len(self.links), dtype=np.bool_))
        values, known = memo
        if pairs is None:
            if not known.all():
                missing = np.flatnonzero(~known)
                values[missing] = self._compute(name, missing)
                known[:] = True
            return values
        pairs = np.asarray(pairs, dtype=np.intp)
        got = known.take(pairs)
        if not got.all():
            missing = pairs[~got]
            values[missing] = self._compute(name, missing)
            known[missing] = True
        return values.take(pairs)

    def _compute(self, name: str, at: IntArray | None) -> F64:
        """``name`` at pairs ``at`` (every pair when ``None``): the receiver-frame offsets
        ``c * dx + s * dy`` and ``c * dy - s * dx`` (``c``, ``s`` the receiver's heading's cosine
        and sine) with the second product added into the first, as :meth:`Neighbours.relative` and
        the dense arrays compute them; the bearing their portable ``atan2`` (compiled:
        :func:`swarmbt.kernels.pmath.atan2`, the same bits)."""
        if name == "bearing":
            return kernel_math.atan2(self.field("rel_y", at), self.field("rel_x", at))
        if self._cos is None or self._sin is None:
            raise ValueError("this neighbourhood was built without headings: no rel_x, rel_y or bearing")
        links = self.links
        if at is None:
            c, s = self._pair_cos_sin
            dx, dy = links.dx, links.dy
        else:
            receivers = links.receivers.take(at)
            c, s = self._cos.take(receivers), self._sin.take(receivers)
            dx, dy = links.dx.take(at), links.dy.take(at)
        if name == "rel_x":
            out = c * dx
            out += s * dy
        else:
            out = c * dy
            out -= s * dx
        return out

    @cached_property
    def _pair_cos_sin(self) -> tuple[F64, F64]:
        """Each pair's receiver's heading's cosine and sine: read by both offsets of every pair."""
        assert self._cos is not None and self._sin is not None
        receivers = self.links.receivers
        return self._cos.take(receivers), self._sin.take(receivers)

    def sent(self, key: str) -> np.ndarray:
        """(pairs,) what the sender of each of the batch's pairs broadcast for ``key``; gathered
        once a step (per message array: a message composed anew is gathered anew)."""
        message = self.messages[key]
        hit = self._sent.get(key)
        if hit is not None and hit[0] is message:
            return hit[1]
        values = np.asarray(message).reshape(-1).take(self.links.senders)
        self._sent[key] = (message, values)
        return values

    def _per_row(self, what: tuple[Any, ...], key: str, compute: Any) -> Any:
        """A reduction of every row's pairs over the values sent for ``key``, computed once a step
        (per message array) and shared by every view: ``compute(sent)`` gives it."""
        message = self.messages[key]
        what = (key, *what)
        hit = self._rows_done.get(what)
        if hit is not None and hit[0] is message:
            return hit[1]
        result = compute(self.sent(key))
        self._rows_done[what] = (message, result)
        return result

    def closer(self, radius: float) -> Neighbourhood:
        """The pairs closer than ``radius``, as a neighbourhood of their own (the same messages and
        headings); made once a step per radius. For the few pairs a node looks at closely -- the
        bodies a robot touches -- without reading the range of every pair it heard."""
        hood = self._closer.get(radius)
        if hood is None:
            links = self.links
            near = links.where(links.dist < radius)
            hood = Neighbourhood(near, self.messages, self._cos, self._sin)
            if self._given:
                keep = np.flatnonzero(links.dist < radius)
                hood._given = {name: values.take(keep) for name, values in self._given.items()}
            self._closer[radius] = hood
        return hood

    def of(self, idx: IntArray | None = None) -> Heard:
        """What robots ``idx`` (global rows; all rows when ``None``) heard, pair by pair.

        Rows come in the order given, and may repeat. The view for every row reads the batch's
        arrays in place; any other picks out the rows' pairs when a per-pair value is first read,
        in time proportional to their number.
        """
        links = self.links
        if idx is None or idx is self._every_seen or _is_every_row(idx, links.rows):
            if idx is not None and not idx.flags.writeable:  # cannot change: need not be checked again
                self._every_seen = idx
            return Heard(self, self._every, links.indptr, None)
        idx = np.asarray(idx, dtype=np.intp)
        starts = links.indptr.take(idx)
        counts = links.indptr.take(idx + 1) - starts
        indptr = np.zeros(len(idx) + 1, dtype=np.intp)
        np.cumsum(counts, out=indptr[1:])
        return Heard(self, idx, indptr, None, starts=starts)

    @cached_property
    def _every(self) -> IntArray:
        return np.arange(self.links.rows)


def _is_every_row(idx: np.ndarray, rows: int) -> bool:
    """Whether ``idx`` is exactly ``0, 1, ..., rows - 1``."""
    if len(idx) != rows:
        return False
    return rows == 0 or (idx[0] == 0 and idx[-1] == rows - 1 and bool((np.diff(idx) == 1).all()))


class Heard:
    """What robots ``rows`` heard, one entry per (receiver, sender) pair; see the module docstring.

    Pair arrays (``sender``, ``range``, ``values(key)``, ...) are aligned: entry ``p`` of each is
    the same pair. ``indptr[k] : indptr[k + 1]`` are the pairs of ``rows[k]``, senders ascending.
    Reductions return one value per row of ``rows``.

    A view of whole rows (:meth:`Neighbourhood.of`) answers the reductions that depend on the
    messages alone (:meth:`count_role`, :meth:`least_nonzero` without ``where``) from results the
    neighbourhood computes once a step for every row: nodes of one step -- and the py_trees
    executor's one-robot ticks -- share them. A narrowed view (:meth:`where`) computes its own.
    """

    def __init__(
        self,
        hood: Neighbourhood,
        rows: IntArray,
        indptr: IntArray,
        pairs: IntArray | None,
        *,
        starts: IntArray | None = None,
    ) -> None:
        self.hood = hood
        self.rows = rows
        """(m,) the receiving robots' global rows."""
        self.indptr = indptr
        """(m + 1,) pair offsets of each receiving robot."""
        self._given_pairs = pairs  # positions in the batch's pair arrays; None: all, or whole rows
        self._starts = starts  # whole rows: where each row's pairs start in the batch's arrays

    @cached_property
    def _pairs(self) -> IntArray | None:
        """Positions of this view's pairs in the batch's pair arrays; None for every row in place."""
        if self._starts is None:
            return self._given_pairs
        counts = np.diff(self.indptr)
        return np.arange(self.indptr[-1]) + np.repeat(self._starts - self.indptr[:-1], counts)

    @property
    def _whole_rows(self) -> bool:
        return self._starts is not None or self._given_pairs is None

    def __len__(self) -> int:
        """Number of pairs."""
        return int(self.indptr[-1])

    def _gather(self, values: np.ndarray) -> np.ndarray:
        pairs = self._pairs
        return values if pairs is None else values.take(pairs)

    def _rows_of(self, per_row: np.ndarray) -> np.ndarray:
        """This view's rows of a per-row result over the whole batch (a copy)."""
        return per_row.copy() if self._given_pairs is None and self._starts is None else per_row.take(self.rows)

    def _global(self, pair: IntArray) -> IntArray:
        """Positions in the batch's pair arrays of this view's pairs ``pair`` (all found)."""
        pairs = self._pairs
        return pair if pairs is None else pairs.take(pair)

    # -- per pair -------------------------------------------------------------------------------------

    @cached_property
    def receiver(self) -> IntArray:
        """(pairs,) position in ``rows`` of each pair's receiving robot."""
        if self._pairs is None:
            return self.hood.links.receivers  # every row, in order: positions are the rows
        return np.repeat(np.arange(len(self.rows)), np.diff(self.indptr))

    @cached_property
    def sender(self) -> IntArray:
        """(pairs,) global row of each pair's sender."""
        return self._gather(self.hood.links.senders)

    @cached_property
    def sender_id(self) -> IntArray:
        """(pairs,) index of each pair's sender within its world (a column of the dense radio)."""
        return self._gather(self.hood._sender_ids)

    @cached_property
    def range(self) -> F64:
        """(pairs,) metres from receiver to sender (``Radio.range``)."""
        return self._gather(self.hood.links.dist)

    @cached_property
    def rel_x(self) -> F64:
        """(pairs,) the sender's position ahead of the receiver, metres (``Radio.rel_x``)."""
        return self.hood.field("rel_x", self._pairs)

    @cached_property
    def rel_y(self) -> F64:
        """(pairs,) the sender's position to the receiver's left, metres (``Radio.rel_y``)."""
        return self.hood.field("rel_y", self._pairs)

    @cached_property
    def bearing(self) -> F64:
        """(pairs,) radians anticlockwise from the receiver's heading to the sender, in (-π, π]
        (``Radio.bearing``: :func:`swarmbt.pmath.atan2` of ``rel_y``, ``rel_x``). Computed for these
        pairs only; to read it at a few pairs, :meth:`pick` it by name."""
        return self.hood.field("bearing", self._pairs)

    def closer(self, radius: float) -> Heard:
        """The pairs closer than ``radius`` (``range < radius``): a narrower view, same rows. For a
        view of whole rows, read from :meth:`Neighbourhood.closer` without reading every pair's
        range."""
        if not self._whole_rows:
            return self.where(self.range < radius)
        return self.hood.closer(radius).of(self.rows)

    def values(self, key: str) -> np.ndarray:
        """(pairs,) what each pair's sender broadcast for ``key`` (its previous step's value)."""
        return self._gather(self.hood.sent(key))

    def from_role(self, *codes: int) -> NDArray[np.bool_]:
        """(pairs,) whether the sender broadcast one of the role ``codes`` (``ctx.role_code(name)``)."""
        return _one_of(self.values("role"), codes)

    def where(self, keep: NDArray[np.bool_]) -> Heard:
        """The pairs where ``keep`` (one flag per pair) holds: a narrower neighbourhood, same rows."""
        keep = np.asarray(keep, dtype=np.bool_)
        if keep.shape != (len(self),):
            raise ValueError(f"keep has shape {keep.shape}, expected one flag per pair ({len(self)},)")
        at = np.flatnonzero(keep)
        pairs = at if self._pairs is None else self._pairs.take(at)
        out = Heard(self.hood, self.rows, np.searchsorted(at, self.indptr), pairs)  # pairs kept before each row's
        for name in ("receiver", "sender", "sender_id", "range", "rel_x", "rel_y", "bearing"):
            if name in self.__dict__:  # already gathered: narrow it rather than gather again
                out.__dict__[name] = self.__dict__[name].take(at)
        return out

    def pick(self, pair: IntArray, values: np.ndarray | str, fill: Any = np.nan) -> np.ndarray:
        """Per row, ``values[pair]``, ``fill`` where ``pair`` is :data:`NONE`.

        ``values`` is a per-pair array, or the name of a per-pair field (``"range"``, ``"bearing"``,
        ``"rel_x"``, ``"rel_y"``, ``"sender"``, ``"sender_id"``), which is then read at the picked
        pairs only: ``heard.pick(pair, "bearing")`` costs one ``atan2`` a robot, not one a pair.
        """
        found = pair >= 0
        at = pair[found]
        if not isinstance(values, str):
            picked = values.take(at)
        elif values in self.__dict__:
            picked = self.__dict__[values].take(at)
        elif values in ("rel_x", "rel_y", "bearing"):
            picked = self.hood.field(values, self._global(at))
        else:
            whole = {"range": self.hood.links.dist, "sender": self.hood.links.senders,
                     "sender_id": self.hood._sender_ids}
            if values not in whole:
                raise ValueError(f"unknown per-pair field {values!r}")
            picked = whole[values].take(self._global(at))
        out = np.full(len(pair), fill, dtype=np.result_type(picked, np.asarray(fill)))
        out[found] = picked
        return out

    # -- per receiving robot --------------------------------------------------------------------------

    def count(self, where: NDArray[np.bool_] | None = None) -> NDArray[np.int64]:
        """(m,) how many senders each robot heard (those where ``where`` holds, when given)."""
        if where is None:
            return np.diff(self.indptr).astype(np.int64)
        return reductions.segment_counts(self._flags(where), self.indptr)

    def _flags(self, where: ArrayLike) -> NDArray[np.bool_]:
        flags = np.asarray(where, dtype=np.bool_)
        if flags.shape != (len(self),):
            raise ValueError(f"expected one flag per pair ({len(self)},), got shape {flags.shape}")
        return flags

    def count_role(self, *codes: int) -> NDArray[np.int64]:
        """(m,) how many senders of one of the role ``codes`` each robot heard."""
        return self.count_sent("role", *codes)

    def count_sent(self, key: str, *values: Any) -> NDArray[np.int64]:
        """(m,) how many senders each robot heard that broadcast one of ``values`` for ``key``
        (``count_sent("nest_gradient", 1)``: the neighbours at the nest)."""
        if not self._whole_rows:
            return self.count(_one_of(self.values(key), values))
        every = self.hood.of()

        def compute(sent: np.ndarray) -> NDArray[np.int64]:
            return every.count(_one_of(sent, values))

        return self._rows_of(self.hood._per_row(("count_sent", values), key, compute))

    def any(self, where: NDArray[np.bool_] | None = None) -> NDArray[np.bool_]:
        """(m,) whether each robot heard any sender (any where ``where`` holds, when given)."""
        if where is None:
            return self.indptr[1:] > self.indptr[:-1]
        return reductions.segment_any(self._flags(where), self.indptr)

    def minimum(self, values: np.ndarray, where: NDArray[np.bool_] | None = None, *, empty: Any) -> np.ndarray:
        """(m,) per robot the least of the per-pair ``values`` (of the pairs where ``where`` holds,
        when given); ``empty`` for a robot with no such pair. Exact in any order, like every minimum.

        ``empty`` must be representable in the values' type: the result has that type.
        """
        values = np.asarray(values)
        if where is not None:
            values = np.where(where, values, np.asarray(empty, dtype=values.dtype))
        return reductions.segment_min(values, self.indptr, empty)

    def least_nonzero(self, key: str, where: NDArray[np.bool_] | None = None) -> tuple[NDArray[Any], IntArray]:
        """Per robot, the least value above zero heard for ``key`` and the pair that brought it.

        Returns ``(value, pair)``: ``value`` 0 and ``pair`` :data:`NONE` where no sender (of those
        where ``where`` holds) broadcast a value above zero. Of several senders with the least value
        the nearest is chosen, and of equally near ones the lowest sender id -- as
        ``follow_gradient`` does. Signal values are hop counts and flags, never negative; a
        negative value is passed over like 0.
        """
        if where is None and self._whole_rows:
            every = self.hood.of()
            value, pair = self.hood._per_row(("least_nonzero",), key, lambda _: every._least_nonzero(key, None))
            if self._starts is None:
                return value.copy(), pair.copy()
            pair = pair.take(self.rows)
            found = pair >= 0
            local = np.where(found, pair - self._starts + self.indptr[:-1], NONE)
            return value.take(self.rows), local
        return self._least_nonzero(key, where)

    def _least_nonzero(self, key: str, where: NDArray[np.bool_] | None) -> tuple[NDArray[Any], IntArray]:
        return reductions.least_nonzero(self.values(key), self.range, where, self.indptr)

    def nearest(self, where: NDArray[np.bool_] | None = None) -> IntArray:
        """(m,) per robot the pair of its nearest sender (of those where ``where`` holds), the lowest
        sender id among equally near ones; :data:`NONE` where there is none."""
        ones = np.ones(len(self), dtype=np.int8)
        return reductions.least_nonzero(ones, self.range, where, self.indptr)[1]

    def sum(self, terms: ArrayLike) -> F64:
        """Per robot, the sum of per-pair ``terms`` over its pairs.

        The sum is the sequential left fold of the robot's terms in pair order -- ascending sender
        row -- from +0.0: ``acc = 0.0; for t in terms: acc += t``; a robot that heard nobody gets
        +0.0 (:func:`swarmbt.kernels.reductions.segment_sums`). Since the fold never reaches -0.0,
        a term 0.0 changes no sum: masking terms to zero gives the bits of narrowing the pairs.

        ``terms`` is (pairs,) or (k, pairs) -- several quantities at once, e.g. a vector's x and y,
        in one call -- and the result (m,) or (k, m).
        """
        t = np.asarray(terms, dtype=np.float64)
        flat = t.ndim == 1
        t2 = t[None, :] if flat else t
        if t2.ndim != 2 or t2.shape[1] != len(self):
            raise ValueError(f"terms must be (pairs,) or (k, pairs) with pairs = {len(self)}, got {t.shape}")
        out = reductions.segment_sums(t2, self.indptr)
        return out[0] if flat else out


def _one_of(values: np.ndarray, codes: tuple[Any, ...]) -> NDArray[np.bool_]:
    """Where ``values`` is one of ``codes``."""
    out = np.zeros(len(values), dtype=np.bool_)
    for code in codes:
        out |= values == code
    return out


__all__ = ["NONE", "Heard", "Neighbourhood"]
