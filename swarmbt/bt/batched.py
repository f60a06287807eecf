"""The batched executor: every robot of every world ticks in one pass over the tree.

The tree is compiled once into pre-order-numbered nodes, each a pair of Python closures -- ``tick``
(rows in, statuses out) and ``halt`` (``stop(INVALID)`` for rows) -- over per-node, per-row state
arrays: the status of every node for every row (one ``int8`` matrix), the current child of
selectors and memory sequences, the counters of ``repeat``/``retry``, the start step of
``timeout`` and the final status of ``oneshot``.

**Emulating py_trees exactly.** Each closure performs, for a set of rows, the operations py_trees'
``tick``/``stop`` would perform for each of those robots alone (``py_trees.behaviour``,
``composites`` and ``decorators``): ``initialise`` when the previous status is not RUNNING,
``terminate`` on completion or interruption, a non-running sequence or parallel first stopping its
non-INVALID children, a selector whose winning child changed stopping the children after it,
memory composites resuming from their current child (a memory selector first stopping the children
before it), parallel synchronisation and policies, decorators stopping a still-running child,
``repeat``/``retry`` counters reset on ``initialise``, the oneshot's final status, the guard failing
(and stopping its child) when its condition fails. Rows are split with masks wherever robots'
paths diverge, and each subset continues through the same code; the calls one robot receives
therefore come in exactly the order py_trees would make them, while calls for different robots
interleave freely -- which is harmless, because a node touches only its own rows.

**Fast paths.** The cost that matters is Python overhead per node, not per robot: a subtree with
no rows is never entered, masks are boolean arrays over the rows being ticked (no ``np.unique``
or ``np.isin``), and ``stop(INVALID)`` of a subtree whose leaves have no ``terminate`` hook is one
slice assignment -- in pre-order a subtree is a contiguous block of node numbers, and py_trees
leaves every descendant of an interrupted node INVALID. Leaves without ``initialise`` or
``terminate`` hooks skip the masks that decide who gets them. A node whose status is fixed when the
tree is built -- a leaf that says so (``fixed_status()``: ``enabled``, a switch), a status-mapping
decorator over one, a sequence or selector such children decide -- is not ticked: its statuses are
written (:meth:`BatchedRunner._fold`).

Why two executors: the batched one is what makes 100 worlds cost little more than one; the
py_trees one (:mod:`swarmbt.bt.pytrees_exec`) runs the same nodes through py_trees itself and is
the oracle the property tests compare this one against, tick by tick.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from swarmbt.bt import status
from swarmbt.bt.context import IndexArray, KeySpec, TickContext, all_rows, write_rows
from swarmbt.bt.leaves import NodeStatusError, instantiate_leaves, merge_blackboard_keys
from swarmbt.bt.node import Node, WorldInfo
from swarmbt.bt.spec import CompositeSpec, DecoratorSpec, LeafSpec, TreeSpec, children_of, iter_nodes

# the status codes as plain ints, for the lookup tables and bytes.translate below
INVALID, SUCCESS, FAILURE, RUNNING = (int(c) for c in (status.INVALID, status.SUCCESS, status.FAILURE, status.RUNNING))
_VALID = bytes([SUCCESS, FAILURE, RUNNING])  # bytes.translate(None, _VALID) leaves the bad codes
_I8 = np.dtype(np.int8)
_SLICE_ROWS = 256  # from this many rows, telling "all rows" apart pays for its check (measured)

TickFn = Callable[[TickContext, IndexArray], np.ndarray]
RowsFn = Callable[[TickContext, IndexArray], None]

# update() of the status-mapping decorators, as lookup tables indexed by the child's status.
_LUT: dict[str, tuple[int, int, int, int]] = {
    #                       INVALID  SUCCESS  FAILURE  RUNNING
    "inverter": (INVALID, FAILURE, SUCCESS, RUNNING),
    "success_is_failure": (INVALID, FAILURE, FAILURE, RUNNING),
    "failure_is_success": (INVALID, SUCCESS, SUCCESS, RUNNING),
    "failure_is_running": (INVALID, SUCCESS, RUNNING, RUNNING),
    "running_is_failure": (INVALID, SUCCESS, FAILURE, FAILURE),
    "running_is_success": (INVALID, SUCCESS, FAILURE, SUCCESS),
    "success_is_running": (INVALID, RUNNING, FAILURE, RUNNING),
}


def _has_hook(node: Node, name: str) -> bool:
    return getattr(type(node), name) is not getattr(Node, name)


@dataclass
class _Info:
    """Compile-time facts about one node."""

    spec: TreeSpec
    pos: str
    end: int = 0  # one past the last descendant (pre-order)
    kids: list[int] = field(default_factory=list)
    hooked: bool = False  # some leaf in this subtree has a terminate hook


class BatchedRunner:
    """Ticks all rows of ``idx`` in one pass over a compiled tree (see the module docstring)."""

    def __init__(self, spec: TreeSpec, *, rows: int, tree_name: str, world: WorldInfo) -> None:
        self.spec = spec
        self.rows = rows
        # Every row, in order: the one array object that stands for "all rows" (all_rows), so that
        # composites and nodes ticked for all of them can tell by identity and write whole
        # columns (write_rows) instead of indexing them.
        self._everyone = all_rows(rows)
        self.tree_name = tree_name
        self._leaves = instantiate_leaves(spec, tree_name=tree_name, world=world)
        self._keys = merge_blackboard_keys(self._leaves)

        infos: list[_Info] = []

        def number(node: TreeSpec, pos: str) -> int:
            k = len(infos)
            info = _Info(node, pos)
            infos.append(info)
            for i, child in enumerate(children_of(node)):
                info.kids.append(number(child, f"{pos}.{i}" if pos else str(i)))
            info.end = len(infos)
            if isinstance(node, LeafSpec):
                info.hooked = _has_hook(self._leaves[pos], "terminate")
            else:
                info.hooked = any(infos[c].hooked for c in info.kids)
            return k

        number(spec, "")
        assert [pos for pos, _ in iter_nodes(spec)] == [i.pos for i in infos]
        self._infos = infos
        self.status = np.zeros((len(infos), rows), dtype=np.int8)
        self._tick: list[TickFn] = [_unset_tick] * len(infos)
        self._halt: list[RowsFn] = [_unset_rows] * len(infos)
        self._fixed: list[int | None] = [None] * len(infos)  # the status of a node _fold decided
        self._fixed_writes: list[list[tuple[int, int]]] = [[] for _ in infos]
        for k in range(len(infos) - 1, -1, -1):  # children before parents
            self._compile(k)
        self._root_tick = self._tick[0]
        self._root_halt = self._halt[0]

    # -- the TreeRunner interface ------------------------------------------------------------------

    def tick(self, ctx: TickContext, idx: IndexArray) -> np.ndarray:
        if len(idx) == 0:
            return np.zeros(0, dtype=np.int8)
        idx = np.asarray(idx, dtype=np.intp)
        if len(idx) == self.rows > _SLICE_ROWS and np.array_equal(idx, self._everyone):
            idx = self._everyone
        out = np.asarray(self._root_tick(ctx, idx), dtype=np.int8)
        return out if out.flags.writeable else out.copy()  # a constant leaf's view is read-only

    def halt(self, ctx: TickContext, idx: IndexArray) -> None:
        idx = np.asarray(idx, dtype=np.intp)
        if len(idx) == 0:
            return
        live = idx[self.status[0][idx] != INVALID]
        if live.size:
            self._root_halt(ctx, live)

    def blackboard_keys(self) -> dict[str, KeySpec]:
        return dict(self._keys)

    def leaf_nodes(self) -> dict[str, Node]:
        return dict(self._leaves)

    def node_statuses(self) -> list[np.ndarray]:
        return [self.status[k].copy() for k in range(len(self._infos))]

    def node_statuses_of(self, rows: IndexArray) -> np.ndarray:
        return self.status[:, rows]

    # -- stopping ----------------------------------------------------------------------------------

    def _blanket(self, a: int, b: int) -> RowsFn:
        """stop(INVALID) for nodes a..b-1 with no terminate hooks: just their statuses."""
        S = self.status
        if b - a == 1:
            Sa = S[a]

            def halt_one(ctx: TickContext, rows: IndexArray) -> None:
                Sa[rows] = INVALID

            return halt_one

        block = S[a:b]
        across = block.T  # (rows, nodes): one fancy index on the first axis
        everyone = self.rows
        singles = [S[x] for x in range(a, b)] if b - a <= 8 else []

        def halt(ctx: TickContext, rows: IndexArray) -> None:
            # The fastest way to blank a block depends on its shape (measured, numpy 2).
            m = len(rows)
            if m == everyone:
                block[:] = INVALID
            elif 4 * m > 3 * everyone:
                # most rows: blank all of them and put back the few that are not stopped
                keep = np.ones(everyone, dtype=bool)
                keep[rows] = False
                others = np.flatnonzero(keep)
                saved = block[:, others]
                block[:] = INVALID
                block[:, others] = saved
            elif m > 256 and singles:
                for Sx in singles:
                    Sx[rows] = INVALID
            else:
                across[rows] = INVALID

        return halt

    def _invalidator(self, kids: list[int]) -> RowsFn | None:
        """``for child in kids: if child.status != INVALID: child.stop(INVALID)`` for rows.

        Runs of consecutive children without terminate hooks collapse into one assignment (an
        INVALID child's subtree is INVALID already, so blanking it changes nothing).
        """
        if not kids:
            return None
        infos, S = self._infos, self.status
        ops: list[tuple[int, int, int]] = []  # (first, end, hooked child or -1)
        for c in kids:
            if infos[c].hooked:
                ops.append((c, infos[c].end, c))
            elif ops and ops[-1][2] == -1 and ops[-1][1] == c:
                ops[-1] = (ops[-1][0], infos[c].end, -1)
            else:
                ops.append((c, infos[c].end, -1))
        if len(ops) == 1 and ops[0][2] == -1:
            return self._blanket(ops[0][0], ops[0][1])
        steps: list[tuple[RowsFn, np.ndarray | None]] = [
            (self._blanket(a, b), None) if c == -1 else (self._halt[c], S[c]) for a, b, c in ops
        ]

        def stop_valid(ctx: TickContext, rows: IndexArray) -> None:
            for halt, Sc in steps:
                if Sc is None:
                    halt(ctx, rows)
                    continue
                s = Sc[rows]
                n_invalid = s.tobytes().count(INVALID)
                if n_invalid == 0:
                    halt(ctx, rows)
                elif n_invalid < len(rows):
                    halt(ctx, rows[s != INVALID])

        return stop_valid

    def _running_stopper(self, kids: list[int]) -> RowsFn:
        """``for child in kids: if child.status == RUNNING: child.stop(INVALID)`` for rows."""
        S = self.status
        steps = [(self._halt[c], S[c]) for c in kids]

        def stop_running(ctx: TickContext, rows: IndexArray) -> None:
            for halt, Sc in steps:
                s = Sc[rows]
                n_running = s.tobytes().count(RUNNING)
                if n_running == len(rows):
                    halt(ctx, rows)
                elif n_running:
                    halt(ctx, rows[s == RUNNING])

        return stop_running

    def _stopping_halt(self, Sk: np.ndarray, *stoppers: RowsFn) -> RowsFn:
        """stop(INVALID) of a composite whose subtree has terminate hooks: its children stopped
        by ``stoppers`` in turn, then its own status."""

        def halt(ctx: TickContext, rows: IndexArray) -> None:
            for stop in stoppers:
                stop(ctx, rows)
            Sk[rows] = INVALID

        return halt

    def _reader(self, Sk: np.ndarray) -> Callable[[IndexArray], np.ndarray]:
        """``Sk[idx]``, as a copy, by slice when ``idx`` is the canonical all-rows array."""
        everyone = self._everyone

        def statuses(idx: IndexArray) -> np.ndarray:
            return Sk.copy() if idx is everyone else Sk[idx]

        return statuses

    # -- compiling ---------------------------------------------------------------------------------

    def _compile(self, k: int) -> None:
        info = self._infos[k]
        spec = info.spec
        if not info.hooked:
            self._halt[k] = self._blanket(k, info.end)
        if isinstance(spec, LeafSpec):
            self._compile_leaf(k, self._leaves[info.pos])
        elif isinstance(spec, CompositeSpec):
            if spec.kind == "sequence":
                self._compile_sequence(k, spec.memory)
            elif spec.kind == "selector":
                self._compile_selector(k, spec.memory)
            else:
                self._compile_parallel(k, spec)
        else:
            self._compile_decorator(k, spec)
        writes = self._fold(k)
        if writes is not None:
            self._fixed[k] = writes[0][1]
            self._fixed_writes[k] = writes
            self._tick[k] = self._constant_tick(writes)

    def _fold(self, k: int) -> list[tuple[int, int]] | None:
        """When node ``k`` returns one status for every row on every tick whatever the robots read
        -- a fixed-status leaf (``enabled``), a status-mapping decorator over one that succeeds or
        fails, a sequence or selector decided by such children before any other -- the statuses
        one tick writes, ``(node, status)``, ``k``'s first; else None.

        The children after the one that decides are never ticked, so they stay INVALID, as they
        would in py_trees; nothing here runs, so nothing needs initialising or terminating.
        """
        info = self._infos[k]
        spec = info.spec
        if isinstance(spec, LeafSpec):
            node = self._leaves[info.pos]
            code = _fixed_status(node)
            if code is None or _has_hook(node, "initialise") or _has_hook(node, "terminate"):
                return None
            return [(k, code)]
        if isinstance(spec, DecoratorSpec):
            child = info.kids[-1]
            code = self._fixed[child]
            if spec.kind not in _LUT or code not in (SUCCESS, FAILURE):
                return None
            return [(k, _LUT[spec.kind][code]), *self._fixed_writes[child]]
        if not isinstance(spec, CompositeSpec) or spec.kind not in ("sequence", "selector") or not info.kids:
            return None
        go_on = SUCCESS if spec.kind == "sequence" else FAILURE
        below: list[tuple[int, int]] = []
        for c in info.kids:
            code = self._fixed[c]
            if code not in (SUCCESS, FAILURE):  # not fixed, or RUNNING: the composite would remember it
                return None
            below += self._fixed_writes[c]
            if code != go_on:
                return [(k, code), *below]
        return [(k, go_on), *below]

    def _compile_leaf(self, k: int, node: Node) -> None:
        Sk = self.status[k]
        update = node.update
        init = node.initialise if _has_hook(node, "initialise") else None
        term = node.terminate if _has_hook(node, "terminate") else None
        where = f"node '{node.name or type(node).__name__}' at position '{node.path}'"

        def check(out: object, idx: IndexArray) -> np.ndarray:
            arr = np.asarray(out)
            if arr.shape != idx.shape:
                raise NodeStatusError(f"{where} returned {arr.shape} statuses for {idx.shape[0]} rows")
            arr = arr.astype(np.int8)
            bad = arr.tobytes().translate(None, _VALID)
            if bad:
                raise NodeStatusError(
                    f"{where} returned status {np.int8(bad[0])}; update must return SUCCESS, FAILURE "
                    "or RUNNING"
                )
            return arr

        def tick(ctx: TickContext, idx: IndexArray) -> np.ndarray:
            n = len(idx)
            if init is not None:
                s = Sk[idx]
                n_running = s.tobytes().count(RUNNING)
                if n_running == 0:
                    init(ctx, idx)
                elif n_running < n:
                    init(ctx, idx[s != RUNNING])
            out = update(ctx, idx)
            if type(out) is not np.ndarray or out.dtype is not _I8 or len(out) != n:
                out = check(out, idx)
            b = out.tobytes()
            if b.translate(None, _VALID):
                out = check(out, idx)
            if term is not None:
                n_success = b.count(SUCCESS)
                if n_success == n:
                    term(ctx, idx, SUCCESS)
                elif n_success:
                    term(ctx, idx[out == SUCCESS], SUCCESS)
                n_failure = b.count(FAILURE)
                if n_failure == n:
                    term(ctx, idx, FAILURE)
                elif n_failure:
                    term(ctx, idx[out == FAILURE], FAILURE)
            write_rows(Sk, idx, out)
            return out

        self._tick[k] = tick
        if term is not None:

            def halt(ctx: TickContext, rows: IndexArray) -> None:
                term(ctx, rows, INVALID)
                Sk[rows] = INVALID

            self._halt[k] = halt

    def _constant_tick(self, writes: list[tuple[int, int]]) -> TickFn:
        """The tick of a node :meth:`_fold` decided: the statuses written, and a read-only view
        of a column of the node's status returned, without calling anything."""
        codes = np.full(self.rows, writes[0][1], dtype=np.int8)
        codes.flags.writeable = False
        S = self.status
        rows_codes = [(S[x], code) for x, code in writes]
        if len(rows_codes) == 1:
            Sk, code = rows_codes[0]

            def tick_one(ctx: TickContext, idx: IndexArray) -> np.ndarray:
                write_rows(Sk, idx, code)
                return codes[: len(idx)]

            return tick_one

        def tick(ctx: TickContext, idx: IndexArray) -> np.ndarray:
            for Sx, c in rows_codes:
                write_rows(Sx, idx, c)
            return codes[: len(idx)]

        return tick

    def _compile_sequence(self, k: int, memory: bool) -> None:
        kids = self._infos[k].kids
        Sk = self.status[k]
        cur = np.zeros(self.rows, dtype=np.intp)  # the running child (memory)
        ticks = [self._tick[c] for c in kids]
        stop_all = self._invalidator(kids)
        assert stop_all is not None
        stop_after = [self._invalidator(kids[j + 1 :]) for j in range(len(kids))]
        statuses = self._reader(Sk)

        def fresh_start(ctx: TickContext, idx: IndexArray) -> int:
            # Not RUNNING: stop every non-INVALID child and start again from the first.
            s = Sk[idx]
            n_running = s.tobytes().count(RUNNING)
            if n_running < len(idx):
                rows = idx if n_running == 0 else idx[s != RUNNING]
                stop_all(ctx, rows)
                if memory:
                    cur[rows] = 0
            return n_running

        def tick(ctx: TickContext, idx: IndexArray) -> np.ndarray:
            s = statuses(idx)
            resumed = s.tobytes().count(RUNNING)
            if resumed < len(idx):
                stop_all(ctx, idx if resumed == 0 else idx[s != RUNNING])
            # Rows that were not running had every child stopped just now, so the children after
            # the one that stops them are INVALID already: only resumed rows need stopping there.
            act = idx
            for j, child_tick in enumerate(ticks):
                cs = child_tick(ctx, act)
                n_success = cs.tobytes().count(SUCCESS)
                if n_success == len(act):
                    continue
                after = stop_after[j] if resumed else None
                if n_success == 0:
                    if after is not None:
                        after(ctx, act)
                    write_rows(Sk, act, cs)
                    return statuses(idx)
                going = cs == SUCCESS
                if after is not None:
                    after(ctx, act[~going])
                # the rows that stop here get their status; the others get SUCCESS for now, and
                # their own status when they stop at a later child or come out at the end
                write_rows(Sk, act, cs)
                act = act[going]
            Sk[act] = SUCCESS
            return statuses(idx)

        def tick_memory(ctx: TickContext, idx: IndexArray) -> np.ndarray:
            fresh_start(ctx, idx)
            start = cur[idx]
            alive = np.ones(len(idx), dtype=bool)
            for j, child_tick in enumerate(ticks):
                sel = alive & (start <= j)
                if not np.count_nonzero(sel):
                    continue
                pos = np.flatnonzero(sel)
                rows = idx[pos]
                cs = child_tick(ctx, rows)
                if cs.tobytes().count(SUCCESS) < len(rows):
                    stopped = cs != SUCCESS
                    alive[pos[stopped]] = False
                    done = rows[stopped]
                    Sk[done] = cs[stopped]
                    cur[done] = j
                    if not np.count_nonzero(alive):
                        return Sk[idx]
            Sk[idx[alive]] = SUCCESS
            return Sk[idx]

        self._tick[k] = tick_memory if memory else tick
        if self._infos[k].hooked:
            self._halt[k] = self._stopping_halt(Sk, stop_all)

    def _compile_selector(self, k: int, memory: bool) -> None:
        kids = self._infos[k].kids
        Sk = self.status[k]
        # The current child: the running one while RUNNING, else the first. int8 so that a
        # byte count tells how many rows already had child j current.
        cur: NDArray[np.signedinteger[Any]] = np.zeros(
            self.rows, dtype=np.int8 if len(kids) < 128 else np.int16
        )
        wide = cur.dtype != np.int8
        ticks = [self._tick[c] for c in kids]
        stop_all = self._invalidator(kids)
        assert stop_all is not None
        stop_after = [self._invalidator(kids[j + 1 :]) for j in range(len(kids))]
        stop_one = [self._invalidator([c]) for c in kids]
        statuses = self._reader(Sk)

        def fresh_start(ctx: TickContext, idx: IndexArray) -> int:
            s = statuses(idx)
            n_running = s.tobytes().count(RUNNING)
            if n_running < len(idx):
                cur[idx if n_running == 0 else idx[s != RUNNING]] = 0
            return n_running

        def finish(ctx: TickContext, j: int, done: IndexArray, dst: np.ndarray) -> None:
            # RUNNING or SUCCESS at child j: if the current child changed, stop the ones after it.
            after = stop_after[j]
            if after is not None:
                c = cur[done]
                n_same = np.count_nonzero(c == j) if wide else c.tobytes().count(j)
                if n_same == 0:
                    after(ctx, done)
                elif n_same < len(done):
                    after(ctx, done[c != j])
            write_rows(Sk, done, dst)
            write_rows(cur, done, j)

        def tick(ctx: TickContext, idx: IndexArray) -> np.ndarray:
            fresh_start(ctx, idx)
            act = idx
            for j, child_tick in enumerate(ticks):
                cs = child_tick(ctx, act)
                n_failure = cs.tobytes().count(FAILURE)
                if n_failure == len(act):
                    continue
                if n_failure == 0:
                    finish(ctx, j, act, cs)
                    return statuses(idx)
                failed = cs == FAILURE
                won = ~failed
                finish(ctx, j, act[won], cs[won])
                act = act[failed]
            Sk[act] = FAILURE
            return statuses(idx)

        def tick_memory(ctx: TickContext, idx: IndexArray) -> np.ndarray:
            n_running = fresh_start(ctx, idx)
            start = cur[idx]
            if n_running:
                for j in range(len(kids) - 1):
                    before = start > j
                    if not np.count_nonzero(before):
                        break
                    stop_one[j](ctx, idx[before])  # type: ignore[misc]
            alive = np.ones(len(idx), dtype=bool)
            for j, child_tick in enumerate(ticks):
                sel = alive & (start <= j)
                if not np.count_nonzero(sel):
                    continue
                pos = np.flatnonzero(sel)
                rows = idx[pos]
                cs = child_tick(ctx, rows)
                if cs.tobytes().count(FAILURE) < len(rows):
                    won = cs != FAILURE
                    alive[pos[won]] = False
                    finish(ctx, j, rows[won], cs[won])
                    if not np.count_nonzero(alive):
                        return statuses(idx)
            Sk[idx[alive]] = FAILURE
            return statuses(idx)

        self._tick[k] = tick_memory if memory else tick
        if self._infos[k].hooked:
            self._halt[k] = self._stopping_halt(Sk, stop_all)

    def _compile_parallel(self, k: int, spec: CompositeSpec) -> None:
        S, kids = self.status, self._infos[k].kids
        Sk = S[k]
        ticks = [(self._tick[c], S[c]) for c in kids]
        column = np.array(kids, dtype=np.intp)[:, None]
        selected = np.array(spec.selected, dtype=np.intp)
        stop_all = self._invalidator(kids)
        stop_running = self._running_stopper(kids)
        assert stop_all is not None
        sync = spec.synchronise
        policy = spec.policy

        def tick(ctx: TickContext, idx: IndexArray) -> np.ndarray:
            n = len(idx)
            s = Sk[idx]
            n_running = s.tobytes().count(RUNNING)
            if n_running < n:
                stop_all(ctx, idx if n_running == 0 else idx[s != RUNNING])
            for child_tick, Sc in ticks:
                if sync:
                    cs = Sc[idx]
                    n_done = cs.tobytes().count(SUCCESS)
                    if n_done == 0:
                        child_tick(ctx, idx)
                    elif n_done < n:
                        child_tick(ctx, idx[cs != SUCCESS])
                else:
                    child_tick(ctx, idx)
            C = S[column, idx]  # (children, rows)
            new = np.full(n, RUNNING, dtype=np.int8)
            if policy == "success_on_one":
                if C.tobytes().count(SUCCESS):
                    new[(C == SUCCESS).any(axis=0)] = SUCCESS
            else:
                need = C if policy == "success_on_all" else C[selected]
                n_success = need.tobytes().count(SUCCESS)
                if n_success == need.size:
                    new[:] = SUCCESS
                elif n_success >= need.shape[0]:
                    new[(need == SUCCESS).all(axis=0)] = SUCCESS
            if C.tobytes().count(FAILURE):
                new[(C == FAILURE).any(axis=0)] = FAILURE
            n_running = new.tobytes().count(RUNNING)
            if n_running < n:
                # stop(SUCCESS or FAILURE): stop the children still running.
                stop_running(ctx, idx if n_running == 0 else idx[new != RUNNING])
            Sk[idx] = new
            return new

        self._tick[k] = tick
        if self._infos[k].hooked:
            self._halt[k] = self._stopping_halt(Sk, stop_running, stop_all)

    def _compile_decorator(self, k: int, spec: DecoratorSpec) -> None:
        S, info = self.status, self._infos[k]
        Sk = S[k]
        child = info.kids[-1]  # a guard's condition is kids[0]
        Sc = S[child]
        child_tick = self._tick[child]
        child_halt = self._halt[child]
        kind = spec.kind
        tick: TickFn

        if kind in _LUT:
            lut = np.array(_LUT[kind], dtype=np.int8)
            kills = kind in ("running_is_failure", "running_is_success")

            def tick(ctx: TickContext, idx: IndexArray) -> np.ndarray:
                cs = child_tick(ctx, idx)
                new = lut.take(cs)
                if kills:
                    # Decorator.stop(new) stops a child that is still running.
                    n_running = cs.tobytes().count(RUNNING)
                    if n_running == len(idx):
                        child_halt(ctx, idx)
                    elif n_running:
                        child_halt(ctx, idx[cs == RUNNING])
                Sk[idx] = new
                return new

        elif kind in ("repeat", "retry"):
            times = int(spec.params["times"])
            count = np.zeros(self.rows, dtype=np.int64)
            counted = SUCCESS if kind == "repeat" else FAILURE
            on_last = np.int8(SUCCESS if kind == "repeat" else FAILURE)
            on_more = np.int8(RUNNING)

            def tick(ctx: TickContext, idx: IndexArray) -> np.ndarray:
                s = Sk[idx]
                n_running = s.tobytes().count(RUNNING)
                if n_running < len(idx):
                    count[idx if n_running == 0 else idx[s != RUNNING]] = 0  # initialise()
                cs = child_tick(ctx, idx)
                if not cs.tobytes().count(counted):
                    Sk[idx] = cs
                    return cs
                hit = cs == counted
                rows = idx[hit]
                c = count[rows] + 1
                count[rows] = c
                new = cs.copy()
                new[hit] = np.where(c >= times, on_last, on_more)
                Sk[idx] = new
                return new

        elif kind == "timeout":
            steps = int(spec.params["steps"])
            started = np.zeros(self.rows, dtype=np.int64)

            def tick(ctx: TickContext, idx: IndexArray) -> np.ndarray:
                s = Sk[idx]
                n_running = s.tobytes().count(RUNNING)
                if n_running < len(idx):
                    started[idx if n_running == 0 else idx[s != RUNNING]] = ctx.step  # initialise()
                cs = child_tick(ctx, idx)
                if cs.tobytes().count(RUNNING):
                    running = np.flatnonzero(cs == RUNNING)
                    rows = idx[running]
                    late = (ctx.step - started[rows]) >= steps
                    if np.count_nonzero(late):
                        child_halt(ctx, rows[late])
                        cs = cs.copy()
                        cs[running[late]] = FAILURE
                Sk[idx] = cs
                return cs

        elif kind == "oneshot":
            final = np.zeros(self.rows, dtype=np.int8)  # 0: not completed yet
            on_completion = spec.params["policy"] == "on_completion"

            def tick(ctx: TickContext, idx: IndexArray) -> np.ndarray:
                fin = final[idx]
                n_open = fin.tobytes().count(INVALID)
                if n_open == 0:
                    Sk[idx] = fin  # bouncing: update() returns the final status
                    return fin
                todo = idx if n_open == len(idx) else idx[fin == INVALID]
                cs = child_tick(ctx, todo)
                # terminate(new_status) records the final status when the policy accepts it.
                b = cs.tobytes()
                if b.count(RUNNING) < len(todo) if on_completion else b.count(SUCCESS):
                    keep = cs != RUNNING if on_completion else cs == SUCCESS
                    final[todo[keep]] = cs[keep]
                Sk[todo] = cs
                if n_open == len(idx):
                    return cs
                closed = fin != INVALID
                Sk[idx[closed]] = fin[closed]
                return Sk[idx]

        elif kind == "eternal_guard":
            cond = info.kids[0]
            Scond = S[cond]
            cond_tick = self._tick[cond]
            cond_halt = self._halt[cond]

            def tick(ctx: TickContext, idx: IndexArray) -> np.ndarray:
                verdict = cond_tick(ctx, idx)
                n_false = verdict.tobytes().count(FAILURE)
                rows = idx
                if n_false:
                    ok = verdict != FAILURE
                    bad = idx if n_false == len(idx) else idx[~ok]
                    # stop(FAILURE): stop a running child.
                    s = Sc[bad]
                    if s.tobytes().count(RUNNING):
                        child_halt(ctx, bad[s == RUNNING])
                    Sk[bad] = FAILURE
                    if n_false == len(idx):
                        return Sk[idx]
                    rows = idx[ok]
                cs = child_tick(ctx, rows)
                if cs.tobytes().count(RUNNING) < len(rows):
                    done = rows[cs != RUNNING]
                    c = Scond[done]
                    if c.tobytes().count(RUNNING):
                        cond_halt(ctx, done[c == RUNNING])
                Sk[rows] = cs
                return cs if rows is idx else Sk[idx]

            if info.hooked:

                def halt_guard(ctx: TickContext, rows: IndexArray) -> None:
                    child_halt(ctx, rows)
                    c = Scond[rows]
                    n_invalid = c.tobytes().count(INVALID)
                    if n_invalid < len(rows):
                        cond_halt(ctx, rows if n_invalid == 0 else rows[c != INVALID])
                    Sk[rows] = INVALID

                self._halt[k] = halt_guard

        else:
            raise AssertionError(f"unhandled decorator {kind!r}")

        self._tick[k] = tick
        if info.hooked and kind != "eternal_guard":

            def halt(ctx: TickContext, rows: IndexArray) -> None:
                child_halt(ctx, rows)  # Decorator.stop(INVALID) stops its child unconditionally
                Sk[rows] = INVALID

            self._halt[k] = halt


def _fixed_status(node: Node) -> int | None:
    """The status ``node`` returns for every row on every tick, when it says it has one.

    A node class may define ``fixed_status()``, returning SUCCESS, FAILURE or RUNNING when its
    ``update`` reads nothing, writes nothing and returns that status for every row (``enabled``,
    whose answer is a tree parameter), or None. Only the batched executor uses it, to skip the call.
    """
    ask = getattr(node, "fixed_status", None)
    code = ask() if callable(ask) else None
    if code is None:
        return None
    code = int(code)
    if code not in (SUCCESS, FAILURE, RUNNING):
        raise NodeStatusError(f"node '{node.name or type(node).__name__}' at position '{node.path}' "
                              f"has fixed status {code}; it must be SUCCESS, FAILURE or RUNNING")
    return code


def _unset_tick(ctx: TickContext, idx: IndexArray) -> np.ndarray:
    raise AssertionError("node compiled out of order")


def _unset_rows(ctx: TickContext, idx: IndexArray) -> None:
    raise AssertionError("node compiled out of order")
