"""The py_trees executor: every robot ticks its own real py_trees tree (the oracle).

Each robot row gets a tree of genuine ``py_trees.composites`` and ``py_trees.decorators`` built from
the spec, so that py_trees' own code decides which node runs, which is initialised, and which is
stopped. Leaves are :class:`LeafAdapter` behaviours that call the shared batched node with a
one-element index (``np.array([row])``); since a node only reads and writes its robots' rows, one
robot at a time computes exactly what the batched executor computes for all robots at once.

Two decorators need small subclasses, because py_trees' versions measure or check something a
simulated robot does not have:

* :class:`StepTimeout` mirrors ``py_trees.decorators.Timeout`` but counts simulation steps
  (``ctx.step``) from ``initialise`` instead of wall-clock seconds -- a simulation must not depend
  on how fast the machine runs it;
* :class:`SubtreeGuard` is ``py_trees.decorators.EternalGuard`` whose condition is a subtree
  ticked for this robot (SUCCESS or RUNNING mean true). py_trees' guard attaches a client to its
  process-global ``Blackboard``; we never do (see below), so its constructor is bypassed. A guard
  that stops also stops its condition subtree if that is still running (and, when interrupted,
  whatever it left behind), so that running conditions are terminated like running children.

**No py_trees Blackboard.** py_trees' ``Blackboard`` is one process-wide key-value store: trees of
different robots, worlds and runs would share (and leak) keys, and its clients are registered
globally forever. Robots' blackboards are the columnar :class:`~swarmbt.bt.context.Blackboard`
rows that the nodes already read and write through the ``TickContext``.

**The reference kernels.** Ticks and halts run inside :func:`swarmbt.kernels.reference_kernels`:
the nodes' kernels (steering, springs, the clock force, the portable math, the pair reductions) run
their plain NumPy references here, the per-robot code a reader checks, while the batched executor
runs the compiled twins. So the tests that hold the two executors equal hold the twins to their
references on whole scenarios too.

Trees are built lazily, on a robot's first tick: building is a one-off cost, and rows that are
never ticked (robots in another phase) never pay it.
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from typing import Any

import numpy as np
import py_trees
from py_trees.behaviour import Behaviour
from py_trees.common import OneShotPolicy, ParallelPolicy, Status

from swarmbt.bt import status as st
from swarmbt.bt.context import IndexArray, KeySpec, TickContext
from swarmbt.bt.leaves import NodeStatusError, instantiate_leaves, merge_blackboard_keys
from swarmbt.bt.node import Node, WorldInfo
from swarmbt.bt.spec import CompositeSpec, DecoratorSpec, LeafSpec, TreeSpec, iter_nodes
from swarmbt.kernels import reference_kernels

_SIMPLE: dict[str, type[py_trees.decorators.Decorator]] = {
    "inverter": py_trees.decorators.Inverter,
    "success_is_failure": py_trees.decorators.SuccessIsFailure,
    "failure_is_success": py_trees.decorators.FailureIsSuccess,
    "failure_is_running": py_trees.decorators.FailureIsRunning,
    "running_is_failure": py_trees.decorators.RunningIsFailure,
    "running_is_success": py_trees.decorators.RunningIsSuccess,
    "success_is_running": py_trees.decorators.SuccessIsRunning,
}
_ONESHOT = {
    "on_success": OneShotPolicy.ON_SUCCESSFUL_COMPLETION,
    "on_completion": OneShotPolicy.ON_COMPLETION,
}


# -- names -----------------------------------------------------------------------------------------


def node_name(spec: TreeSpec) -> str:
    """The display name of a node: its label, or its type with its settings."""
    if spec.label:
        return spec.label
    if isinstance(spec, LeafSpec):
        return leaf_name(spec)
    if isinstance(spec, CompositeSpec):
        if spec.kind != "parallel":
            return spec.kind
        details = spec.policy
        if spec.policy == "success_on_selected":
            details += f" {list(spec.selected)}"
        if spec.synchronise:
            details += ", synchronise"
        return f"parallel({details})"
    if spec.kind in ("repeat", "retry", "timeout", "oneshot"):
        settings = ", ".join(f"{k}={v}" for k, v in spec.params.items())
        return f"{spec.kind}({settings})"
    return spec.kind


def leaf_name(spec: LeafSpec) -> str:
    """``hears_role(role=beacon, at_least=5)``: the node's name and the parameters the tree sets."""
    name = spec.node.name or spec.node.__name__
    values = spec.params.model_dump(exclude_unset=True)
    if not values:
        return name
    return f"{name}({', '.join(f'{k}={_show(v)}' for k, v in values.items())})"


def _show(value: Any) -> str:
    if isinstance(value, list | tuple):
        return "[" + ", ".join(_show(v) for v in value) + "]"
    if isinstance(value, dict):
        return "{" + ", ".join(f"{k}: {_show(v)}" for k, v in value.items()) + "}"
    return str(value)


# -- behaviours ------------------------------------------------------------------------------------


class LeafAdapter(Behaviour):
    """A batched :class:`~swarmbt.bt.node.Node` ticked for one robot row by py_trees.

    ``context`` returns the current tick's context (set by the runner before each tick or halt).
    """

    def __init__(self, name: str, node: Node, row: int, context: Callable[[], TickContext]) -> None:
        super().__init__(name)
        self.node = node
        self.row_idx = np.array([row], dtype=np.intp)
        self.context = context

    def initialise(self) -> None:
        self.node.initialise(self.context(), self.row_idx)

    def update(self) -> Status:
        code = int(np.asarray(self.node.update(self.context(), self.row_idx))[0])
        if code not in (1, 2, 3):
            raise NodeStatusError(
                f"node '{self.node.name or type(self.node).__name__}' at position '{self.node.path}' "
                f"returned status {code}; update must return SUCCESS, FAILURE or RUNNING"
            )
        return st.TO_PY_TREES[code]

    def terminate(self, new_status: Status) -> None:
        self.node.terminate(self.context(), self.row_idx, st.FROM_PY_TREES[new_status])


class StepTimeout(py_trees.decorators.Decorator):
    """``py_trees.decorators.Timeout`` in simulation steps.

    ``initialise`` records the step; after the child ticks, if it is still RUNNING and ``steps``
    steps have passed since then, the child is stopped (INVALID) and the timeout fails. A child may
    therefore run on ticks ``s .. s + steps - 1`` and is cut off on the tick of step ``s + steps``.
    """

    def __init__(self, name: str, child: Behaviour, steps: int, clock: Callable[[], int]) -> None:
        super().__init__(name=name, child=child)
        self.steps = steps
        self.clock = clock
        self.start = 0

    def initialise(self) -> None:
        self.start = self.clock()

    def update(self) -> Status:
        if self.decorated.status == Status.RUNNING and self.clock() - self.start >= self.steps:
            self.feedback_message = "timed out"
            self.decorated.stop(Status.INVALID)
            return Status.FAILURE
        return self.decorated.status


class SubtreeGuard(py_trees.decorators.EternalGuard):
    """``py_trees.decorators.EternalGuard`` whose condition is a subtree ticked every tick.

    The condition subtree is listed first in ``children`` (so it shows in displays and
    ``iterate()``), but ``decorated`` is the guarded child, as in every py_trees decorator.
    """

    def __init__(self, name: str, child: Behaviour, condition: Behaviour) -> None:
        # Deliberately not EternalGuard.__init__: it attaches a process-global blackboard client.
        py_trees.decorators.Decorator.__init__(self, name=name, child=child)
        self.guard = condition
        condition.parent = self
        self.children.insert(0, condition)
        self.condition = functools.partial(self._evaluate)

    def _evaluate(self) -> Status:
        self.guard.tick_once()
        return self.guard.status

    def stop(self, new_status: Status) -> None:
        super().stop(new_status)
        if self.guard.status == Status.RUNNING or (
            new_status == Status.INVALID and self.guard.status != Status.INVALID
        ):
            self.guard.stop(Status.INVALID)


# -- building --------------------------------------------------------------------------------------


def build_py_tree(
    spec: TreeSpec,
    make_leaf: Callable[[str, LeafSpec], Behaviour],
    clock: Callable[[], int],
) -> tuple[Behaviour, list[Behaviour]]:
    """A py_trees tree for ``spec`` and its nodes in pre-order (guard conditions included).

    ``make_leaf(position, leaf)`` builds each leaf behaviour; ``clock()`` gives the current step
    for timeouts.
    """
    flat: list[Behaviour] = []

    def build(node: TreeSpec, pos: str) -> Behaviour:
        slot = len(flat)
        flat.append(None)  # type: ignore[arg-type]  # filled below, keeping pre-order
        name = node_name(node)

        def sub(i: int) -> str:
            return f"{pos}.{i}" if pos else str(i)

        out: Behaviour
        if isinstance(node, LeafSpec):
            out = make_leaf(pos, node)
        elif isinstance(node, CompositeSpec):
            kids = [build(c, sub(i)) for i, c in enumerate(node.children)]
            if node.kind == "sequence":
                out = py_trees.composites.Sequence(name, memory=node.memory, children=kids)
            elif node.kind == "selector":
                out = py_trees.composites.Selector(name, memory=node.memory, children=kids)
            else:
                policy: ParallelPolicy.Base
                if node.policy == "success_on_all":
                    policy = ParallelPolicy.SuccessOnAll(synchronise=node.synchronise)
                elif node.policy == "success_on_one":
                    policy = ParallelPolicy.SuccessOnOne()
                else:
                    policy = ParallelPolicy.SuccessOnSelected(
                        children=[kids[i] for i in node.selected], synchronise=node.synchronise
                    )
                out = py_trees.composites.Parallel(name, policy=policy, children=kids)
        else:
            out = _decorator(node, name, pos, sub, build, clock)
        flat[slot] = out
        return out

    root = build(spec, "")
    return root, flat


def _decorator(
    node: DecoratorSpec,
    name: str,
    pos: str,
    sub: Callable[[int], str],
    build: Callable[[TreeSpec, str], Behaviour],
    clock: Callable[[], int],
) -> Behaviour:
    if node.kind == "eternal_guard":
        assert node.condition is not None
        condition = build(node.condition, sub(0))
        return SubtreeGuard(name, build(node.child, sub(1)), condition)
    child = build(node.child, sub(0))
    if node.kind in _SIMPLE:
        return _SIMPLE[node.kind](name=name, child=child)
    if node.kind == "oneshot":
        return py_trees.decorators.OneShot(name=name, child=child, policy=_ONESHOT[node.params["policy"]])
    if node.kind == "repeat":
        return py_trees.decorators.Repeat(name=name, child=child, num_success=node.params["times"])
    if node.kind == "retry":
        return py_trees.decorators.Retry(name=name, child=child, num_failures=node.params["times"])
    if node.kind == "timeout":
        return StepTimeout(name, child, node.params["steps"], clock)
    raise AssertionError(f"unhandled decorator {node.kind!r} at {pos!r}")


# -- the runner ------------------------------------------------------------------------------------


class PyTreesRunner:
    """One py_trees tree per robot row; ``tick`` ticks each row's tree once, in ascending row order."""

    def __init__(self, spec: TreeSpec, *, rows: int, tree_name: str, world: WorldInfo) -> None:
        self.spec = spec
        self.rows = rows
        self.tree_name = tree_name
        self._leaves = instantiate_leaves(spec, tree_name=tree_name, world=world)
        self._keys = merge_blackboard_keys(self._leaves)
        self._n_nodes = sum(1 for _ in iter_nodes(spec))
        self._roots: list[Behaviour | None] = [None] * rows
        self._flat: list[list[Behaviour] | None] = [None] * rows
        self._ctx: TickContext | None = None

    def _context(self) -> TickContext:
        assert self._ctx is not None, "a leaf ran outside tick() or halt()"
        return self._ctx

    def _clock(self) -> int:
        return self._context().step

    def tree(self, row: int) -> Behaviour:
        """Row ``row``'s py_trees tree (built on first use)."""
        root = self._roots[row]
        if root is None:

            def make_leaf(pos: str, leaf: LeafSpec) -> Behaviour:
                return LeafAdapter(node_name(leaf), self._leaves[pos], row, self._context)

            root, flat = build_py_tree(self.spec, make_leaf, self._clock)
            self._roots[row] = root
            self._flat[row] = flat
        return root

    def tick(self, ctx: TickContext, idx: IndexArray) -> np.ndarray:
        """Tick each row's tree once, its nodes' kernels running their plain references."""
        self._ctx = ctx
        out = np.empty(len(idx), dtype=np.int8)
        with reference_kernels():
            for i, row in enumerate(np.asarray(idx).tolist()):
                root = self.tree(row)
                root.tick_once()
                out[i] = st.FROM_PY_TREES[root.status]
        return out

    def halt(self, ctx: TickContext, idx: IndexArray) -> None:
        self._ctx = ctx
        with reference_kernels():
            for row in np.asarray(idx).tolist():
                root = self._roots[row]
                if root is not None and root.status != Status.INVALID:
                    root.stop(Status.INVALID)

    def blackboard_keys(self) -> dict[str, KeySpec]:
        return dict(self._keys)

    def leaf_nodes(self) -> dict[str, Node]:
        return dict(self._leaves)

    def node_statuses_of(self, rows: IndexArray) -> np.ndarray:
        out = np.zeros((self._n_nodes, len(rows)), dtype=np.int8)
        for j, row in enumerate(np.asarray(rows).tolist()):
            flat = self._flat[row]
            if flat is not None:
                out[:, j] = [st.FROM_PY_TREES[b.status] for b in flat]
        return out

    def node_statuses(self) -> list[np.ndarray]:
        out = [np.zeros(self.rows, dtype=np.int8) for _ in range(self._n_nodes)]
        for row, flat in enumerate(self._flat):
            if flat is not None:
                for k, behaviour in enumerate(flat):
                    out[k][row] = st.FROM_PY_TREES[behaviour.status]
        return out
