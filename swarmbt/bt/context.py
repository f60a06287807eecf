"""What a behaviour node may see and touch during one tick: the :class:`TickContext`.

A node never sees the world. It sees, for the robots it is ticked for (rows ``idx`` of the batch):

* ``bb`` -- the robots' blackboards: one column per key over all robots of all worlds;
* ``senses`` -- proximity sensors (at nest, at food, obstacle ahead) and, for robots that have one,
  a compass;
* ``heard(idx)`` -- what each robot heard this step, pair by pair: the senders it heard, their
  range and bearing in the receiver's own frame, the values in their messages, and the reductions
  nodes need (:mod:`swarmbt.neighbourhood`). ``radio`` holds those pairs and the messages; its
  (rows, n) matrices, one column per sender of the receiver's world, are a deprecated view built
  from the pairs for code written against them;
* ``hardware`` -- the robot's own constants (radio range, top speed, body radius);
* ``uniform`` -- random numbers that depend only on (world seed, step, stream, robot).

Rows are global over the batch (``row = world * n + robot``). What a robot heard is read through
``heard(idx)``, whose cost grows with the pairs heard, never with robots squared. Everything a node
reads is indexed by ``idx``, so a node ticked for one robot (the py_trees executor) computes exactly
what it computes for that robot when ticked for all robots at once (the batched executor).
"""

from __future__ import annotations

import warnings
from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from functools import cached_property
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from swarmbt import rng
from swarmbt.errors import RegistryError, SwarmBTError
from swarmbt.kernels import draws as draws_kernel
from swarmbt.neighbourhood import Heard, Neighbourhood

if TYPE_CHECKING:
    from swarmbt.scenario.model import SwarmSpec

if TYPE_CHECKING:
    from swarmbt.world.neighbours import Neighbours

IndexArray = NDArray[np.intp]

_ALL_ROWS: dict[int, IndexArray] = {}


def all_rows(rows: int) -> IndexArray:
    """The one read-only array ``0 .. rows - 1`` that stands for "every row" of a batch this size.

    The batched executor ticks a tree for every row with this very array, so a node can tell by
    identity (:meth:`TickContext.is_every_row`, :func:`read_rows`, :func:`write_rows`) that it may
    read and write whole columns instead of indexing them. Anything else equal to it is simply
    indexed: same values, a little slower.
    """
    every = _ALL_ROWS.get(rows)
    if every is None:
        every = np.arange(rows, dtype=np.intp)
        every.flags.writeable = False
        every = _ALL_ROWS.setdefault(rows, every)
    return every


def read_rows(column: np.ndarray, idx: IndexArray) -> np.ndarray:
    """``column[idx]`` for a per-row column (a blackboard key, a sense); when ``idx`` is
    ``all_rows(len(column))``, the column itself rather than a copy: read it, never write into it."""
    return column if idx is _ALL_ROWS.get(len(column)) else column[idx]


def write_rows(column: np.ndarray, idx: IndexArray, values: Any) -> None:
    """``column[idx] = values``, as one whole-column write when ``idx`` is ``all_rows(len(column))``."""
    if idx is _ALL_ROWS.get(len(column)):
        column[...] = values
    else:
        column[idx] = values


@dataclass(frozen=True)
class KeySpec:
    """A blackboard key: its dtype, its value at the start of a run, and what it means."""

    dtype: Any
    default: Any = 0
    doc: str = ""
    broadcast: bool = False  # part of the robot's outgoing message


class Blackboard(Mapping[str, np.ndarray]):
    """Columnar blackboards of every robot in a batch: ``bb[key][row]`` is one robot's value.

    This replaces py_trees' process-global ``Blackboard``: each robot's keys live in its own row,
    so nothing can leak between robots, worlds or runs.
    """

    def __init__(self, rows: int) -> None:
        self.rows = rows
        self._columns: dict[str, np.ndarray] = {}
        self.specs: dict[str, KeySpec] = {}

    def declare(self, key: str, spec: KeySpec) -> np.ndarray:
        """Create ``key`` (idempotent for an identical spec) and return its column."""
        if key in self.specs:
            old = self.specs[key]
            if np.dtype(old.dtype) != np.dtype(spec.dtype) or old.default != spec.default:
                raise RegistryError(
                    f"blackboard key '{key}' declared twice with different types or defaults "
                    f"({np.dtype(old.dtype)}={old.default!r} vs {np.dtype(spec.dtype)}={spec.default!r})"
                )
            return self._columns[key]
        self.specs[key] = spec
        col = np.full(self.rows, spec.default, dtype=spec.dtype)
        self._columns[key] = col
        return col

    def __getitem__(self, key: str) -> np.ndarray:
        try:
            return self._columns[key]
        except KeyError:
            raise KeyError(f"blackboard key '{key}' was never declared") from None

    def __iter__(self) -> Iterator[str]:
        return iter(self._columns)

    def __len__(self) -> int:
        return len(self._columns)

    def row(self, r: int) -> dict[str, Any]:
        """One robot's blackboard as a plain dict (for display and tests)."""
        return {k: v[r].item() for k, v in self._columns.items()}


@dataclass
class Senses:
    """Proximity sensors, one value per robot row. ``compass`` is NaN for robots without one."""

    at_nest: NDArray[np.bool_]
    at_food: NDArray[np.bool_]
    obstacle_ahead: NDArray[np.bool_]
    compass: NDArray[np.float64]


DENSE_CELLS = 1 << 25
"""Most cells (rows × n) :class:`Radio`'s deprecated matrices are built for: 256 MiB a float
matrix. A 1,000-robot world is 10⁶ cells; a 10,000-robot one, 10⁸, is refused."""

_WARNED: set[str] = set()  # the deprecated matrices that have warned in this process


def _deprecated_matrix(name: str, doc: str) -> Any:
    """A read-only property for the (rows, n) matrix ``name``, built from the pairs on first read
    (:meth:`Radio.to_dense`) with a :class:`DeprecationWarning` once per attribute a process."""

    def read(self: Radio) -> np.ndarray:
        if name not in _WARNED:
            _WARNED.add(name)
            warnings.warn(
                f"ctx.radio.{name} is deprecated: use ctx.heard(idx) (swarmbt.neighbourhood) for what "
                f"robots heard; the (rows, n) matrices are removed in 0.4",
                DeprecationWarning,
                stacklevel=2,
            )
        return self.to_dense(name)

    return property(read, doc=doc)


class Radio:
    """What every robot heard this step: the pairs of :attr:`neighbourhood` (``ctx.heard(idx)``).

    ``messages[key]`` -- shape (worlds, n): what each robot broadcast (the previous step's values).
    ``world_of`` -- each row's world.

    The (rows, n) matrices ``heard``, ``range``, ``bearing``, ``rel_x`` and ``rel_y`` (one row per
    receiver, one column per sender of its world; NaN, and ``heard`` False, at every sender not
    heard) are deprecated: each is built from the pairs the first time it is read on a radio, with
    a :class:`DeprecationWarning`, and refused beyond :data:`DENSE_CELLS` cells. New node code
    reads the pairs; :meth:`to_dense` builds a matrix without the warning, for debugging and tests.
    """

    def __init__(self, neighbourhood: Neighbourhood, world_of: NDArray[np.intp]) -> None:
        self.neighbourhood = neighbourhood
        self.messages: Mapping[str, np.ndarray] = neighbourhood.messages
        self.world_of = world_of
        self._dense: dict[str, np.ndarray] = {}

    @classmethod
    def from_matrices(
        cls,
        heard: NDArray[np.bool_],
        range: NDArray[np.float64],
        bearing: NDArray[np.float64],
        rel_x: NDArray[np.float64],
        rel_y: NDArray[np.float64],
        messages: Mapping[str, np.ndarray],
        world_of: NDArray[np.intp],
    ) -> Radio:
        """A radio made by hand from (rows, n) matrices (the node test harness's), its links those
        ``heard`` marks, each carrying the range, bearing and offsets given there
        (:meth:`Neighbourhood.from_matrices`)."""
        return cls(Neighbourhood.from_matrices(heard, range, rel_x, rel_y, bearing, messages), world_of)

    @property
    def links(self) -> Neighbours:
        """The pairs that heard each other (:class:`~swarmbt.world.neighbours.Neighbours`)."""
        return self.neighbourhood.links

    def to_dense(self, name: str) -> np.ndarray:
        """The (rows, n) matrix of ``heard``, ``range``, ``bearing``, ``rel_x`` or ``rel_y`` built
        from the pairs (kept for this radio): NaN, and ``heard`` False, where no link is."""
        if name not in ("heard", "range", "bearing", "rel_x", "rel_y"):
            raise ValueError(f"unknown radio matrix {name!r} (heard, range, bearing, rel_x, rel_y)")
        kept = self._dense.get(name)
        if kept is not None:
            return kept
        links = self.links
        cells = links.rows * links.n
        if cells > DENSE_CELLS:
            raise SwarmBTError(
                f"ctx.radio.{name} is a (rows, n) matrix, {links.rows:,} × {links.n:,} here, too large to "
                f"build; read what robots heard through ctx.heard(idx) (swarmbt.neighbourhood) instead"
            )
        if name == "heard":
            out: np.ndarray = links.to_dense()
        else:
            flat = np.full(cells, np.nan)
            flat[links.receivers * links.n + links.sender_ids] = getattr(self.neighbourhood.of(), name)
            out = flat.reshape(links.rows, links.n)
        self._dense[name] = out
        return out

    heard = _deprecated_matrix("heard", "(rows, n) bool: robot ``row`` heard robot ``j`` of its world (deprecated).")
    range = _deprecated_matrix("range", "(rows, n) metres to each sender heard, NaN elsewhere (deprecated).")
    bearing = _deprecated_matrix("bearing", "(rows, n) radians anticlockwise from the receiver's heading (deprecated).")
    rel_x = _deprecated_matrix("rel_x", "(rows, n) each sender ahead of its receiver, its own frame (deprecated).")
    rel_y = _deprecated_matrix("rel_y", "(rows, n) each sender to the left of its receiver (deprecated).")

    def values(self, key: str, idx: IndexArray) -> np.ndarray:
        """(len(idx), n): the ``key`` value each robot of ``idx`` heard from each sender, 0 if unheard
        (deprecated with the matrices: ``ctx.heard(idx).values(key)`` gives it per pair)."""
        sent = np.take(self.messages[key], self.world_of[idx], axis=0)  # whole rows: quicker than [ ]
        return np.where(np.take(self.heard, idx, axis=0), sent, np.zeros((), dtype=sent.dtype))


@dataclass
class TickContext:
    """Everything a node may read during one tick; see the module docstring."""

    step: int
    n: int
    seeds: NDArray[np.uint64]  # (worlds,)
    world_of: NDArray[np.intp]  # (rows,)
    local: NDArray[np.intp]  # (rows,) robot index within its world
    bb: Blackboard
    senses: Senses
    radio: Radio
    hardware: SwarmSpec
    roles: tuple[str, ...]
    signals: Mapping[str, str] = field(default_factory=dict)  # name -> "gradient" | "flood"

    def uniform(self, stream: int, idx: IndexArray, draw: int = 0) -> NDArray[np.float64]:
        """Uniform [0, 1) numbers for robots ``idx``, from this node's ``stream``.

        The same numbers as ``rng.uniform(seed of each robot's world, step, stream, robot, draw)``,
        computed by one compiled kernel (:mod:`swarmbt.kernels.draws`) from the step's keys.
        """
        return self.uniforms(stream, idx, (draw,))[0]

    def uniforms(self, stream: int, idx: IndexArray, draws: Sequence[int]) -> list[NDArray[np.float64]]:
        """``[uniform(stream, idx, d) for d in draws]``, sharing the work the draws have in common
        (one call of :func:`swarmbt.kernels.draws.uniforms`: the hash of :mod:`swarmbt.rng`)."""
        return list(draws_kernel.uniforms(self.step_keys, self.world_of[idx], self.local[idx], stream, draws))

    @cached_property
    def step_keys(self) -> NDArray[np.uint64]:
        """Each world's (seed, step) part of the random-number hash (``rng.step_prefix_u64``):
        the same for every draw of the step, so computed once."""
        return rng.step_prefix_u64(self.seeds, self.step)

    def heard(self, idx: IndexArray) -> Heard:
        """What robots ``idx`` heard this step, one entry per (receiver, sender) pair, with the
        reductions a node needs (:class:`swarmbt.neighbourhood.Heard`). The cost grows with the
        pairs heard, never with robots squared.

        The batched executor ticks the children of a composite with one index array while they
        all succeed, so consecutive nodes often ask for the same rows: asked again with the very
        same array object, this returns the view it made last (its pairs and the values it has
        gathered shared), since what a robot heard does not change within a tick."""
        slot = self._last_heard
        last = slot[0]
        if last is not None and last[0] is idx:
            return last[1]
        view = self.radio.neighbourhood.of(idx)
        slot[0] = (idx, view)
        return view

    @cached_property
    def _last_heard(self) -> list[tuple[IndexArray, Heard] | None]:
        """One slot: the last view :meth:`heard` made, with the very ``idx`` array it was made for
        (kept so that the array cannot be freed and its id reused while the view is)."""
        return [None]

    def heard_values(self, key: str) -> tuple[IndexArray, np.ndarray]:
        """``(indptr, values)`` over the whole batch's pairs: ``indptr[r]:indptr[r + 1]`` are the
        pairs row ``r`` heard (senders ascending), ``values`` what each pair's sender broadcast for
        ``key``. The arrays a kernel reads in place to test many robots' pairs in one call
        (:mod:`swarmbt.kernels.heard_rows`); ``heard(idx).values(key)`` is the same values, the
        rows' pairs picked out. Read them, never write into them."""
        hood = self.radio.neighbourhood
        return hood.links.indptr, hood.sent(key)

    def heard_field(self, name: str) -> np.ndarray:
        """A per-pair field -- ``rel_x``, ``rel_y`` or ``bearing`` -- of every pair of the batch,
        aligned with :meth:`heard_values`: for a kernel that reads many robots' pairs in place
        (computed once a step, shared with every view). Read it, never write into it."""
        return self.radio.neighbourhood.field(name)

    def role_code(self, role: str) -> int:
        """The integer stored in the ``role`` key for ``role``."""
        return self.roles.index(role)

    def is_every_row(self, idx: IndexArray) -> bool:
        """Whether ``idx`` is the batch's :func:`all_rows` array itself (not merely equal to it)."""
        return idx is _ALL_ROWS.get(len(self.world_of))

    def set_motion(self, idx: IndexArray, vx: np.ndarray | float, vy: np.ndarray | float) -> None:
        """Ask robots ``idx`` to move with velocity (vx, vy) m/step in their own frame this step."""
        write_rows(self.bb["cmd_x"], idx, vx)
        write_rows(self.bb["cmd_y"], idx, vy)
