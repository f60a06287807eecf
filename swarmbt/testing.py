"""Unit-testing behaviour nodes: a few hand-placed robots, one node, ticked step by step.

A node sees the world only through a :class:`~swarmbt.bt.context.TickContext`, so it can be tested
without physics: :class:`NodeHarness` builds that context by hand -- k robots in one or more worlds,
their blackboards, senses and messages, and what each one heard (from robot poses and the radio
range, or link by link) -- and ticks the node the way the executors do::

    h = NodeHarness("follow_gradient", {"signal": "food_gradient"}, robots=3,
                    signals={"food_gradient": "gradient"})
    h.place([(0, 0, 0), (0.5, 0, 0), (0, 0.5, 0)])      # x, y, heading per robot
    h.broadcast("food_gradient", [0, 2, 3])
    statuses = h.tick()                                  # one status per robot
    assert h.bb["cmd_x"][0] > 0

A situation the world would take many steps to reach is set by hand: :meth:`Harness.set_signal`
gives robots a gradient's value together with the counters the world keeps for it (``steps`` steps
at that value), ``sense(compass=...)`` a heading, ``pullers=`` the robots with a compass, and
``set`` any blackboard key (``clock_angle``, ``line_angle``, …). :class:`TreeHarness` finds
``subtree:`` names in the tree library too, so a shipped tree runs with its parameters set::

    h = TreeHarness({"subtree": {"name": "sweep", "with": {"line_stalled": False}}},
                    robots=5, pullers=[0, 1], signals={"nest_gradient": "gradient"})

Parameters go through the node's ``Params`` exactly as in a tree file (a bare scalar fills the
``primary`` parameter), and ``setup`` checks them against the harness's world, so a test sees the
same errors a scenario would. Each tick also checks the node's side of the contract: one ``int8``
status per ticked robot, and no writes to robots it was not ticked for (:class:`HarnessError`).

:func:`assert_rows_independent` is the check every node must pass: ticking all robots at once (the
batched executor) and one robot at a time, in either order (the py_trees executor), give
bit-identical statuses and blackboards. :func:`check_node_class` lists what a node class is missing
before it can be registered and described (a name, a doc, a description per parameter).
"""

from __future__ import annotations

import copy
import re
from collections.abc import Callable, Mapping, Sequence
from typing import Any, Self

import numpy as np
from numpy.typing import ArrayLike, NDArray
from pydantic import ValidationError

from swarmbt import pmath
from swarmbt.bt import status
from swarmbt.bt.context import Blackboard, IndexArray, KeySpec, Radio, Senses, TickContext
from swarmbt.bt.node import REGISTRY, Node, NodeParams, Registry, WorldInfo
from swarmbt.bt.runner import ExecutorKind, TreeRunner, build_runner
from swarmbt.bt.scripted import IsolatedRegistry
from swarmbt.bt.spec import CompositeSpec, DecoratorSpec, LeafSpec, TreeSpec, iter_nodes, parse_tree
from swarmbt.errors import KeyPath, ScenarioError, SwarmBTError, did_you_mean
from swarmbt.pairs import ahead_of, left_of
from swarmbt.scenario.checks import TreeLibrary
from swarmbt.scenario.model import SwarmSpec
from swarmbt.scenario.yamlsafe import PositionMap
from swarmbt.world.layout import pullers_of
from swarmbt.world.signals import signal_keys

__all__ = [
    "MOTION_KEYS",
    "Harness",
    "HarnessError",
    "NodeHarness",
    "TreeHarness",
    "assert_rows_independent",
    "builtin_keys",
    "check_node_class",
    "make_node",
    "node_params",
    "signal_keys",
]

MOTION_KEYS = ("cmd_x", "cmd_y", "force_x", "force_y")
"""Keys the simulation clears before every decide step (and so does :meth:`NodeHarness.tick`)."""

_STATUSES = (int(status.SUCCESS), int(status.FAILURE), int(status.RUNNING))


class HarnessError(SwarmBTError):
    """A node broke its side of the tick contract (status shape or codes, writes to other robots)."""


# -- parameters and construction ------------------------------------------------------------------


def _registry_for(cls: type[Node]) -> Registry:
    """The global registry if it holds ``cls`` under its name, else a registry holding only ``cls``."""
    if cls.name in REGISTRY.names() and REGISTRY.get(cls.name) is cls:
        return REGISTRY
    reg = IsolatedRegistry()
    reg.register(cls)
    return reg


def _no_subtrees(name: str, path: KeyPath) -> tuple[Any, KeyPath]:
    raise ScenarioError(f"a single node cannot refer to subtree '{name}'", path)


def node_params(node: type[Node] | str, raw: Any, *, world: WorldInfo) -> NodeParams:
    """Validate ``raw`` into the node's ``Params`` and check it against ``world``, as a tree file is checked.

    ``raw`` is what would follow the node's name in YAML: a mapping, a bare scalar for the
    ``primary`` parameter, or None. The parsing is the tree loader's own (:func:`swarmbt.bt.spec.parse_tree`),
    so errors are the same :class:`~swarmbt.errors.ScenarioError` a scenario would raise, with a key
    path starting at the node's name (``follow_gradient.signal``) and a did-you-mean.
    """
    cls = REGISTRY.get(node) if isinstance(node, str) else node
    if isinstance(raw, NodeParams):
        if not isinstance(raw, cls.Params):
            raise ScenarioError(f"parameters for '{cls.name}' must be {cls.__qualname__}.Params", (cls.name,))
        cls(raw).bind(world)
        return raw
    spec = parse_tree({cls.name: raw}, (), resolve=_no_subtrees, world=world, registry=_registry_for(cls))
    assert isinstance(spec, LeafSpec)
    return spec.params


def make_node(
    node: type[Node] | str,
    params: Any = None,
    *,
    world: WorldInfo,
    stream: int = 0,
    path: str = "",
) -> Node:
    """Look up (by name or class), validate parameters, construct, and ``setup`` against ``world``."""
    cls = REGISTRY.get(node) if isinstance(node, str) else node
    instance = cls(node_params(cls, params, world=world), stream=stream, path=path)
    instance.setup(world)
    return instance


def builtin_keys() -> dict[str, KeySpec]:
    """Keys every robot has whatever its tree (docs/architecture.md), as the simulation declares them."""
    from swarmbt.sim import builtin_keys as sim_keys

    return sim_keys()


def _hardware(hardware: SwarmSpec | Mapping[str, Any] | None, robots: int, pullers: int,
              roles: Sequence[str] | None) -> SwarmSpec:
    if isinstance(hardware, SwarmSpec):
        return hardware.model_copy(update={"robots": robots, "pullers": pullers})
    data = dict(hardware or {})
    data.setdefault("robots", robots)
    data.setdefault("pullers", pullers)
    if roles is not None:
        data["roles"] = tuple(roles)
        data.setdefault("initial_role", data["roles"][0])
    try:
        return SwarmSpec.model_validate(data)
    except ValidationError as exc:
        err = exc.errors()[0]
        loc = tuple(p for p in err["loc"] if isinstance(p, str | int))
        raise ScenarioError(str(err["msg"]).removeprefix("Value error, "), ("swarm", *loc)) from None


# -- the harness ----------------------------------------------------------------------------------


class Harness:
    """``worlds`` × ``robots`` hand-made robots: their blackboards, senses and radio, ticked step by step.

    Rows are numbered like the simulation's: row ``w * robots + i`` is robot ``i`` of world ``w``.
    Robots hear nothing until you :meth:`place` them (everyone within ``comm_range`` of a robot is
    heard, with range and bearing in its own frame) or :meth:`link` them by hand. Every key with
    ``broadcast`` set (role, puller, gradients, floods) is broadcast from the blackboard as it
    stands when the step starts; :meth:`broadcast` overrides what robots send. ``pullers=K`` makes
    the last K robots of each world pullers, as in a run; ``pullers=[i, …]`` names them (the same
    robots in every world). A puller's compass reads its heading.

    Subclasses say what is ticked: :class:`NodeHarness` one node, :class:`TreeHarness` a whole tree.
    """

    def __init__(
        self,
        *,
        robots: int = 1,
        worlds: int = 1,
        signals: Mapping[str, str] | None = None,
        roles: Sequence[str] | None = None,
        phases: Sequence[str] = (),
        pullers: int | Sequence[int] = 0,
        hardware: SwarmSpec | Mapping[str, Any] | None = None,
        seed: int | Sequence[int] = 0,
        step: int = 1,
        keys: Mapping[str, KeySpec] | None = None,
    ) -> None:
        if robots < 1 or worlds < 1:
            raise ValueError("a harness needs at least one robot in at least one world")
        self.local = np.tile(np.arange(robots, dtype=np.intp), worlds)
        if isinstance(pullers, int):
            puller = pullers_of(self.local, robots, pullers)
        else:
            chosen = sorted(set(int(p) for p in pullers))
            if any(not 0 <= p < robots for p in chosen):
                raise ValueError(f"pullers {chosen} are not all robots of 0 to {robots - 1}")
            puller = np.isin(self.local, chosen)
            pullers = len(chosen)
        self.hardware = _hardware(hardware, robots, pullers, roles)
        self.n = robots
        self.worlds = worlds
        self.rows = robots * worlds
        self.world = WorldInfo(
            signals=dict(signals or {}),
            roles=tuple(self.hardware.roles),
            robots=robots,
            pullers=pullers,
            phases=tuple(phases),
        )
        self.step = step
        if isinstance(seed, int):
            self.seeds = np.arange(seed, seed + worlds, dtype=np.uint64)
        else:
            self.seeds = np.asarray(list(seed), dtype=np.uint64)
            if self.seeds.shape != (worlds,):
                raise ValueError(f"give one seed per world ({worlds}), got {len(self.seeds)}")
        self.world_of = np.repeat(np.arange(worlds, dtype=np.intp), robots)

        self.bb = Blackboard(self.rows)
        self._declare(builtin_keys() | signal_keys(self.world.signals) | dict(keys or {}))
        self.bb["role"][:] = self.hardware.roles.index(self.hardware.initial_role)
        self.bb["puller"][:] = puller

        self.poses = np.zeros((self.rows, 3), dtype=np.float64)
        self.senses = Senses(
            at_nest=np.zeros(self.rows, dtype=bool),
            at_food=np.zeros(self.rows, dtype=bool),
            obstacle_ahead=np.zeros(self.rows, dtype=bool),
            compass=np.where(self.bb["puller"], 0.0, np.nan),
        )
        shape = (self.rows, self.n)
        self.heard = np.zeros(shape, dtype=bool)
        self.range = np.zeros(shape, dtype=np.float64)
        self.bearing = np.zeros(shape, dtype=np.float64)
        self.rel_x = np.zeros(shape, dtype=np.float64)
        self.rel_y = np.zeros(shape, dtype=np.float64)
        self.sent: dict[str, np.ndarray] = {}
        self.last = np.full(self.rows, status.INVALID, dtype=np.int8)
        self._pinned: set[str] = set()

    def _declare(self, keys: Mapping[str, KeySpec]) -> None:
        for key, spec in keys.items():
            self.bb.declare(key, spec)

    @property
    def label(self) -> str:
        """What is being ticked, for error messages."""
        return type(self).__name__

    # -- arranging the situation ------------------------------------------------------------------

    def _column(self, values: ArrayLike, count: int, dtype: Any = None) -> np.ndarray:
        arr = np.asarray(values, dtype=dtype)
        if arr.ndim == 0:
            return np.full(count, arr, dtype=arr.dtype)
        arr = arr.reshape(-1)
        if arr.shape != (count,):
            raise ValueError(f"expected {count} values (or one), got {arr.size}")
        return arr

    def _rows(self, rows: ArrayLike | None) -> IndexArray:
        if rows is None:
            return np.arange(self.rows, dtype=np.intp)
        idx = np.asarray(rows, dtype=np.intp).reshape(-1)
        if len(np.unique(idx)) != len(idx) or (len(idx) and (idx.min() < 0 or idx.max() >= self.rows)):
            raise ValueError(f"rows must be distinct, in 0..{self.rows - 1}: {idx.tolist()}")
        return np.sort(idx)

    def set(self, key: str, values: ArrayLike, rows: ArrayLike | None = None) -> None:
        """Write blackboard ``key`` for ``rows`` (default all): one value, or one per row.

        A motion key (``cmd_x``, ``cmd_y``, ``force_x``, ``force_y``) written here survives the
        clearing at the start of the next tick, so a test can hand a force to ``move_along_force``.
        """
        idx = self._rows(rows)
        col = self.bb[key]
        col[idx] = self._column(values, len(idx), col.dtype)
        if key in MOTION_KEYS:
            self._pinned.add(key)

    def sense(
        self,
        *,
        at_nest: ArrayLike | None = None,
        at_food: ArrayLike | None = None,
        obstacle_ahead: ArrayLike | None = None,
        compass: ArrayLike | None = None,
        rows: ArrayLike | None = None,
    ) -> None:
        """Set proximity sensors (and compass readings, NaN for none) for ``rows`` (default all)."""
        idx = self._rows(rows)
        for name, values in (("at_nest", at_nest), ("at_food", at_food), ("obstacle_ahead", obstacle_ahead),
                             ("compass", compass)):
            if values is not None:
                col = getattr(self.senses, name)
                col[idx] = self._column(values, len(idx), col.dtype)

    def set_signal(self, name: str, values: ArrayLike, *, steps: int = 1, rows: ArrayLike | None = None) -> None:
        """Give ``rows`` (default all) the value of signal ``name`` the world would leave after ``steps`` steps of it.

        A gradient's hop count comes with the two counters the world keeps beside it:
        ``<name>.zero_for`` is ``steps`` where the value is 0 and 0 elsewhere, ``<name>.nonzero_for``
        the other way round -- what ``signal_zero_for`` and the phases' ``zero_for`` switches read.
        So ``set_signal("puller_gradient", 0, steps=1000)`` is a robot that has heard of no puller
        for 1000 steps. A flood keeps only its bit. The harness does not advance the counters from
        step to step (the world does); robots send the values as they send any broadcast key.
        """
        kinds = self.world.signals
        if name not in kinds:
            hint = did_you_mean(name, kinds)
            raise ValueError(f"no signal '{name}' in this harness (signals: {', '.join(sorted(kinds)) or 'none'})"
                             + (f"; did you mean '{hint}'?" if hint else ""))
        if steps < 1:
            raise ValueError(f"a value is held for at least one step, not {steps}")
        self.set(name, values, rows)
        if kinds[name] == "gradient":
            held = self.bb[name][self._rows(rows)]
            self.set(f"{name}.zero_for", np.where(held == 0, steps, 0), rows)
            self.set(f"{name}.nonzero_for", np.where(held == 0, 0, steps), rows)

    def place(self, poses: ArrayLike, world: int | None = None) -> None:
        """Put robots at ``(x, y[, heading])``: every robot of ``world``, or of every world (None).

        Recomputes the radio of the worlds placed: each robot hears every other robot of its world
        within ``comm_range``, with range, bearing and relative position in its own frame (the
        simulation's geometry). Links added by hand in those worlds are replaced. Pullers' compass
        readings follow their headings.
        """
        arr = np.asarray(poses, dtype=np.float64)
        count = self.n if world is not None else self.rows
        arr = arr.reshape(count, -1)
        if arr.shape[1] == 2:
            arr = np.concatenate([arr, np.zeros((count, 1))], axis=1)
        if arr.shape[1] != 3:
            raise ValueError("poses are (x, y) or (x, y, heading) per robot")
        worlds = range(self.worlds) if world is None else [world]
        for k, w in enumerate(worlds):
            rows = slice(w * self.n, (w + 1) * self.n)
            self.poses[rows] = arr[k * self.n : (k + 1) * self.n] if world is None else arr
            pos = self.poses[rows, :2][None]
            heading = self.poses[rows, 2][None]
            x, y = pos[0, :, 0], pos[0, :, 1]
            dx, dy = x[None, :] - x[:, None], y[None, :] - y[:, None]  # robot j less robot i
            dist = np.sqrt(dx * dx + dy * dy)
            sin, cos = pmath.sincos(heading[0])
            rel_x, rel_y = ahead_of(cos[:, None], sin[:, None], dx, dy), left_of(cos[:, None], sin[:, None], dx, dy)
            self.range[rows] = dist
            self.rel_x[rows] = rel_x
            self.rel_y[rows] = rel_y
            self.bearing[rows] = pmath.atan2(rel_y, rel_x)
            self.heard[rows] = (dist <= self.hardware.comm_range) & ~np.eye(self.n, dtype=bool)
        pullers = self.bb["puller"].astype(bool)
        self.senses.compass[pullers] = self.poses[pullers, 2]

    def link(self, receiver: int, sender: int, range: float, bearing: float) -> None:
        """``receiver`` (a row) hears robot ``sender`` of its own world at ``range`` m, ``bearing`` rad."""
        if not 0 <= sender < self.n or sender == self.local[receiver]:
            raise ValueError(f"sender must be another robot of the receiver's world (0..{self.n - 1})")
        r = np.float64(range)
        b = np.float64(bearing)
        self.heard[receiver, sender] = True
        self.range[receiver, sender] = r
        self.bearing[receiver, sender] = b
        sin, cos = pmath.sincos(b)
        self.rel_x[receiver, sender] = r * cos
        self.rel_y[receiver, sender] = r * sin

    def unlink(self, receiver: int, sender: int) -> None:
        """``receiver`` loses the message of robot ``sender`` (as message loss would)."""
        self.heard[receiver, sender] = False

    def broadcast(self, key: str, values: ArrayLike | None) -> None:
        """Set what each robot sends for ``key``: one value per row (or per world × robot).

        ``None`` goes back to sending the blackboard value (for keys declared ``broadcast``).
        """
        if values is None:
            self.sent.pop(key, None)
            return
        dtype = self.bb.specs[key].dtype if key in self.bb.specs else None
        self.sent[key] = self._column(values, self.rows, dtype).reshape(self.worlds, self.n).copy()

    # -- ticking ----------------------------------------------------------------------------------

    def messages(self) -> dict[str, np.ndarray]:
        """Every robot's outgoing message as the next step will hear it: (worlds, robots) per key."""
        out = {
            key: self.bb[key].reshape(self.worlds, self.n).copy()
            for key, spec in self.bb.specs.items()
            if spec.broadcast
        }
        out.update({key: value.copy() for key, value in self.sent.items()})
        return out

    def context(self) -> TickContext:
        """The context a node ticked now would get (messages as they stand now)."""
        radio = Radio.from_matrices(
            heard=self.heard.copy(),
            range=self.range.copy(),
            bearing=self.bearing.copy(),
            rel_x=self.rel_x.copy(),
            rel_y=self.rel_y.copy(),
            messages=self.messages(),
            world_of=self.world_of,
        )
        return TickContext(
            step=self.step,
            n=self.n,
            seeds=self.seeds,
            world_of=self.world_of,
            local=self.local,
            bb=self.bb,
            senses=self.senses,
            radio=radio,
            hardware=self.hardware,
            roles=tuple(self.hardware.roles),
            signals=dict(self.world.signals),
        )

    def _begin(self) -> TickContext:
        for key in MOTION_KEYS:
            if key not in self._pinned:
                self.bb[key][:] = 0.0
        return self.context()

    def _end(self) -> None:
        self._pinned.clear()
        self.step += 1

    def _update(self, ctx: TickContext, idx: IndexArray) -> np.ndarray:
        """Tick whatever this harness holds for rows ``idx``; one status per row."""
        raise NotImplementedError

    def _run(self, ctx: TickContext, idx: IndexArray) -> NDArray[np.int8]:
        others = np.ones(self.rows, dtype=bool)
        others[idx] = False
        before = {key: col[others].copy() for key, col in self.bb.items()}
        out = self._update(ctx, idx)
        if not isinstance(out, np.ndarray) or out.dtype != np.int8 or out.shape != (len(idx),):
            got = f"{type(out).__name__} {getattr(out, 'dtype', '')} {getattr(out, 'shape', '')}"
            raise HarnessError(f"{self.label} must return int8 of shape ({len(idx)},), got {got}")
        bad = ~np.isin(out, _STATUSES)
        if bad.any():
            codes = sorted(set(out[bad].tolist()))
            raise HarnessError(f"{self.label} returned status codes {codes}")
        self.last[idx] = out
        for key, old in before.items():
            new = self.bb[key][others]
            if new.tobytes() != old.tobytes():
                changed = np.flatnonzero(others)[_differs(old, new)]
                raise HarnessError(
                    f"{self.label} ticked for rows {idx.tolist()} wrote '{key}' of rows {changed.tolist()}"
                )
        return out

    def tick(self, rows: ArrayLike | None = None) -> NDArray[np.int8]:
        """One step: tick ``rows`` (default all) together, as the batched executor does.

        The step starts like the simulation's decide step -- motion keys cleared, messages taken
        from the blackboard -- and returns one status per row, in row order.
        """
        idx = self._rows(rows)
        ctx = self._begin()
        out = self._run(ctx, idx)
        self._end()
        return out

    def tick_each(self, rows: ArrayLike | None = None, *, reverse: bool = False) -> NDArray[np.int8]:
        """One step, ticking the rows one at a time (as the py_trees executor does); statuses in row order.

        All rows hear the same messages, composed once at the start of the step.
        """
        idx = self._rows(rows)
        ctx = self._begin()
        out = np.zeros(len(idx), dtype=np.int8)
        order = range(len(idx) - 1, -1, -1) if reverse else range(len(idx))
        for k in order:
            out[k] = self._run(ctx, idx[k : k + 1])[0]
        self._end()
        return out

    # -- inspecting -------------------------------------------------------------------------------

    def row(self, r: int) -> dict[str, Any]:
        """Robot row ``r``'s blackboard as a plain dict."""
        return self.bb.row(r)

    def copy(self) -> Self:
        """An independent copy (blackboards, senses, radio, step, statuses and what is ticked)."""
        return copy.deepcopy(self)


class NodeHarness(Harness):
    """One node ticked for hand-made robots, with the lifecycle an executor gives a leaf.

    ``node`` is a registered name or a :class:`~swarmbt.bt.node.Node` subclass (registered or not);
    ``params`` is what would follow its name in a tree file. ``initialise`` runs for rows whose last
    status was not RUNNING, then ``update``, then ``terminate`` for rows that finished;
    :meth:`interrupt` halts running rows. ``stream`` is the node's random stream (in a tree it
    comes from the node's position). See :class:`Harness` for the robots' world.
    """

    def __init__(
        self,
        node: type[Node] | str,
        params: Any = None,
        *,
        robots: int = 1,
        worlds: int = 1,
        signals: Mapping[str, str] | None = None,
        roles: Sequence[str] | None = None,
        phases: Sequence[str] = (),
        pullers: int | Sequence[int] = 0,
        hardware: SwarmSpec | Mapping[str, Any] | None = None,
        seed: int | Sequence[int] = 0,
        step: int = 1,
        stream: int = 0,
        keys: Mapping[str, KeySpec] | None = None,
    ) -> None:
        super().__init__(robots=robots, worlds=worlds, signals=signals, roles=roles, phases=phases,
                         pullers=pullers, hardware=hardware, seed=seed, step=step, keys=keys)
        name = node if isinstance(node, str) else node.name
        self.node = make_node(node, params, world=self.world, stream=stream, path=f"harness/{name}")
        self._declare(self.node.blackboard_keys())

    @property
    def label(self) -> str:
        return f"node '{self.node.name}'"

    def _update(self, ctx: TickContext, idx: IndexArray) -> np.ndarray:
        fresh = idx[self.last[idx] != status.RUNNING]
        if len(fresh):
            self.node.initialise(ctx, fresh)
        out = self.node.update(ctx, idx)
        if isinstance(out, np.ndarray) and out.shape == (len(idx),):
            for code in (status.SUCCESS, status.FAILURE):
                done = idx[out == code]
                if len(done):
                    self.node.terminate(ctx, done, int(code))
        return out

    def interrupt(self, rows: ArrayLike | None = None) -> None:
        """Halt the node for running ``rows`` (default all), as a composite does when a branch is dropped."""
        idx = self._rows(rows)
        running = idx[self.last[idx] == status.RUNNING]
        if len(running):
            self.node.terminate(self.context(), running, int(status.INVALID))
        self.last[idx] = status.INVALID


def _resolver(subtrees: Mapping[str, Any]) -> Callable[[str, KeyPath], tuple[Any, KeyPath]]:
    """Find ``subtree: NAME`` in ``subtrees`` first, then in the tree library, as a scenario does."""
    library = TreeLibrary(subtrees, PositionMap())

    def resolve(name: str, path: KeyPath) -> tuple[Any, KeyPath]:
        known = library.names()
        if name not in known:
            raise ScenarioError(
                f"unknown subtree '{name}' (not in subtrees= and not in the tree library)",
                path,
                hint=did_you_mean(name, known),
            )
        return library(name, path)

    return resolve


class TreeHarness(Harness):
    """A whole tree ticked for hand-made robots by one of the real executors.

    ``tree`` is what a scenario's ``trees:`` entry holds (parsed and checked by the tree loader,
    with ``subtrees`` resolving ``subtree: <name>`` before the tree library does) or an already
    parsed ``TreeSpec``; a shipped tree with some parameters set is
    ``{"subtree": {"name": "sweep", "with": {"line_stalled": False}}}``. ``executor``
    is ``batched`` or ``py_trees``. :meth:`tick` ticks the root once per step; :meth:`status_of`
    says which labelled branch ran for each robot, and ``runner`` gives the executor itself
    (``runner.node_statuses()`` for every node's last status). A tree's running
    state lives in its executor, so a harness can be copied (and checked with
    :func:`assert_rows_independent`) only before its first tick.
    """

    def __init__(
        self,
        tree: Any,
        *,
        subtrees: Mapping[str, Any] | None = None,
        executor: ExecutorKind = "batched",
        robots: int = 1,
        worlds: int = 1,
        signals: Mapping[str, str] | None = None,
        roles: Sequence[str] | None = None,
        phases: Sequence[str] = (),
        pullers: int | Sequence[int] = 0,
        hardware: SwarmSpec | Mapping[str, Any] | None = None,
        seed: int | Sequence[int] = 0,
        step: int = 1,
        tree_name: str = "tree",
        keys: Mapping[str, KeySpec] | None = None,
    ) -> None:
        super().__init__(robots=robots, worlds=worlds, signals=signals, roles=roles, phases=phases,
                         pullers=pullers, hardware=hardware, seed=seed, step=step, keys=keys)
        if isinstance(tree, LeafSpec | CompositeSpec | DecoratorSpec):
            self.spec: TreeSpec = tree
        else:
            resolve = _resolver(subtrees or {})
            self.spec = parse_tree(tree, ("trees", tree_name), resolve=resolve, world=self.world)
        self.executor: ExecutorKind = executor
        self.tree_name = tree_name
        self.runner: TreeRunner | None = self._build()
        self._declare(self.runner.blackboard_keys())
        self._ticked = False

    def _build(self) -> TreeRunner:
        return build_runner(
            self.executor, self.spec, rows=self.rows, tree_name=self.tree_name, world=self.world
        )

    @property
    def label(self) -> str:
        return f"tree '{self.tree_name}' ({self.executor} executor)"

    def _update(self, ctx: TickContext, idx: IndexArray) -> np.ndarray:
        assert self.runner is not None
        self._ticked = True
        return self.runner.tick(ctx, idx)

    def status_of(self, label: str) -> NDArray[np.int8]:
        """Every row's last status of the node written with ``label:`` (or, if no node has that
        label, of the one leaf of that node name): which branch of a tree ran, robot by robot.

        Raises ``KeyError`` naming the labels there are when ``label`` picks out no node or several.
        """
        assert self.runner is not None
        nodes = list(iter_nodes(self.spec))
        found = [k for k, (_, spec) in enumerate(nodes) if spec.label == label]
        if not found:
            found = [k for k, (_, spec) in enumerate(nodes) if isinstance(spec, LeafSpec) and spec.node.name == label]
        if len(found) != 1:
            labels = sorted({spec.label for _, spec in nodes if spec.label})
            what = "no node" if not found else f"{len(found)} nodes"
            raise KeyError(f"{what} of {self.label} labelled or named {label!r} (labels: {labels})")
        return np.asarray(self.runner.node_statuses()[found[0]], dtype=np.int8)

    def interrupt(self, rows: ArrayLike | None = None) -> None:
        """Halt the tree for ``rows`` (default all), as a phase switch does."""
        assert self.runner is not None
        idx = self._rows(rows)
        self.runner.halt(self.context(), idx)
        self.last[idx] = status.INVALID

    def copy(self) -> Self:
        """An independent copy with a fresh executor; only before the first tick."""
        if self._ticked:
            raise HarnessError(
                "a tree's running state lives in its executor: copy the harness before ticking it"
            )
        runner, self.runner = self.runner, None
        try:
            dup = copy.deepcopy(self)
        finally:
            self.runner = runner
        dup.runner = dup._build()
        return dup


def _differs(a: np.ndarray, b: np.ndarray) -> NDArray[np.bool_]:
    """Per element: do ``a`` and ``b`` differ in their bits (so -0.0 ≠ 0.0 and NaN equals NaN)?"""
    if len(a) == 0:
        return np.zeros(0, dtype=bool)
    ab = np.ascontiguousarray(a).view(np.uint8).reshape(len(a), -1)
    bb = np.ascontiguousarray(b).view(np.uint8).reshape(len(b), -1)
    return np.asarray((ab != bb).any(axis=1))


def assert_rows_independent(
    harness: Harness, steps: int = 3, rows: ArrayLike | None = None
) -> list[NDArray[np.int8]]:
    """Check that ticking all rows at once and one at a time (forwards and backwards) agree exactly.

    Runs ``steps`` steps on three copies of ``harness`` (the harness itself is not changed): one
    ticked in one batch, one row by row, one row by row in reverse order. After every step the
    statuses and every blackboard column must be bit-identical. Raises ``AssertionError`` naming the
    first step, key and rows that differ; returns the batched statuses of each step.
    """
    batched, forward, backward = harness.copy(), harness.copy(), harness.copy()
    history: list[NDArray[np.int8]] = []
    for s in range(steps):
        ref = batched.tick(rows)
        history.append(ref)
        for label, other, got in (
            ("one row at a time", forward, forward.tick_each(rows)),
            ("one row at a time, last row first", backward, backward.tick_each(rows, reverse=True)),
        ):
            if got.tobytes() != ref.tobytes():
                raise AssertionError(
                    f"step {s}: statuses differ between all rows at once {ref.tolist()} "
                    f"and {label} {got.tolist()}"
                )
            for key in batched.bb:
                a, b = batched.bb[key], other.bb[key]
                diff = _differs(a, b)
                if diff.any():
                    where = np.flatnonzero(diff)
                    raise AssertionError(
                        f"step {s}: key '{key}' differs between all rows at once and {label} at rows "
                        f"{where.tolist()}: {a[where].tolist()} vs {b[where].tolist()}"
                    )
    return history


_NAME = re.compile(r"^[a-z][a-z0-9_]*$")


def check_node_class(cls: type[Node]) -> list[str]:
    """What keeps ``cls`` from being a well-formed, documented node; an empty list when nothing does.

    Checks a snake_case ``name``, a ``kind``, a docstring, ``Params`` deriving from ``NodeParams``
    with a description for every field, a ``primary`` that names a field, an ``update`` of its own,
    and that the registry does not hold a different class under the same name.
    """
    problems: list[str] = []
    label = cls.__qualname__
    if not (isinstance(cls, type) and issubclass(cls, Node)):
        return [f"{label} is not a swarmbt.bt.node.Node subclass"]
    if not cls.name:
        problems.append(f"{label} has no 'name'")
    elif not _NAME.match(cls.name):
        problems.append(f"{label}.name '{cls.name}' is not snake_case")
    if cls.kind not in ("condition", "action"):
        problems.append(f"{label}.kind must be 'condition' or 'action', not {cls.kind!r}")
    if not cls.doc():
        problems.append(f"{label} has no docstring (it is the node's description in 'swarmbt behaviors')")
    if not (isinstance(cls.Params, type) and issubclass(cls.Params, NodeParams)):
        problems.append(f"{label}.Params must subclass swarmbt.bt.node.NodeParams")
    else:
        for pname, field in cls.Params.model_fields.items():
            if not (field.description or "").strip():
                problems.append(f"{label}.Params.{pname} has no description (use Field(description=...))")
        if cls.primary is not None and cls.primary not in cls.Params.model_fields:
            problems.append(f"{label}.primary names no parameter: {cls.primary}")
    if cls.update is Node.update:
        problems.append(f"{label} does not implement update()")
    if cls.name and cls.name in REGISTRY.names():
        other = REGISTRY.get(cls.name)
        if other is not cls:
            where = f"{other.__module__}.{other.__qualname__}"
            problems.append(f"name '{cls.name}' is already registered by {where}")
    return problems
