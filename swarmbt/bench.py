"""Measured performance on this machine (``swarmbt bench``).

Three families of figures:

* **world step** -- the cost of one whole step (sense, hear, signals, decide, switch, act, physics,
  broadcast) for 1 × 20, 100 × 20 and 1 × 1000 robots, next to its floor: the time spent inside
  pymunk's own ``Space.step`` for the same bodies in the same run. The trees are a one-node random
  walk, so decide costs little; ``ratio`` = step / floor.
* **obstacles** -- ``world_step_ratio_obstacles_100x20``: the whole step of 100 × 20 robots in an
  arena with 50 obstacle segments over the same step without them (:func:`obstacle_step`).
* **executors** -- ticks of the paper's trees (every phase tree of the shipped ``gradient``,
  ``sweeper`` and ``adaptive`` scenarios) for every robot, by the batched executor and by the
  py_trees executor, on the same states in the same run (:func:`executor_tree`):
  ``executor_speedup_1x20`` and ``executor_speedup_100x20`` (contract keys) are total py_trees time
  over total batched time.
* **occlusion** -- one world of 1,000 robots (the first scale size) running the gradient tree among
  100 short walls, with ``swarm.occlusion`` off and on, taking turns (:func:`occlusion_step`):
  ``occlusion_ratio_1x1000`` (contract key) is the step with occlusion over the step without.
* **scale** -- one world of 1,000 and one of 10,000 robots running the paper's gradient and
  sweeper trees (:func:`scale_case`): the whole step, pymunk's own step for the same bodies, and
  the peak memory, each size and tree measured in a fresh process of its own so that the peak is
  that world's. With ``--large`` (:attr:`Settings.large`) also one world of 100,000 robots
  (``scale`` key ``1x100000``), timed after a few hundred untimed steps (the start cluster spread
  out, the roles settled; a ``scatter`` start would cost more than the run: its placement checks
  each robot against every one placed before it).

:func:`run_all` gathers both into the one JSON document that ``swarmbt bench --json`` prints and
``benchmarks/run_bench.py`` keeps; :class:`Settings` says how much is measured (:data:`FULL`,
:data:`QUICK`), and its ``progress`` hook says how far it has got (:data:`BenchProgress`). Nothing
here is asserted by the test suite: benchmarks report, they do not pass or fail.
"""

from __future__ import annotations

import datetime
import json
import multiprocessing
import platform
import time
import warnings
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np

from swarmbt.bt import status
from swarmbt.bt.context import Blackboard, KeySpec, TickContext
from swarmbt.bt.runner import ExecutorKind, TreeRunner, build_runner
from swarmbt.errors import SwarmBTError
from swarmbt.kernels import pmath
from swarmbt.scenario.checks import LIBRARY_DIR
from swarmbt.scenario.loader import LoadedScenario, load_scenario
from swarmbt.scenario.model import MAX_ROBOTS, Scenario
from swarmbt.sim import Simulation

BenchProgress = Callable[[int, int, str], None]
"""``progress(done, total, doing)``: pieces measured so far, of how many, and what is measured now.

A piece is one checkpoint of one tree on one batch, or one world-step figure; :func:`run_all`
reports when it starts on a tree or a figure and after each piece. Reports come between timed
sections, never inside one, so a display costs the figures nothing."""


class _Wander:
    """A one-node tree: top speed, heading re-drawn at random now and then, stop at obstacles.

    Written as a node author would, on the public kernels (the compiled portable ``sincos``), so
    the world-step figures time the simulation around a node, not NumPy's per-call cost."""

    def __init__(self) -> None:
        self.stream = 1

    def blackboard_keys(self) -> dict[str, KeySpec]:
        return {}

    def tick(self, ctx: TickContext, idx: np.ndarray) -> np.ndarray:
        chance, angle = ctx.uniforms(self.stream, idx, (0, 1))
        turn = np.where(chance < 0.1, (angle - 0.5) * 3.0, 0.0)
        v = np.where(ctx.senses.obstacle_ahead[idx], 0.0, ctx.hardware.max_speed)
        sin, cos = pmath.sincos(turn)
        ctx.set_motion(idx, v * cos + 1e-3, v * sin + np.where(v == 0, 0.01, 0.0))
        return np.full(len(idx), status.RUNNING, dtype=np.int8)

    def halt(self, ctx: TickContext, idx: np.ndarray) -> None:
        pass


def bench_obstacles(segments: int) -> list[dict[str, Any]]:
    """``segments`` wall segments of 0.4 m strewn over the bench's 5 m arena, clear of the start.

    They stand on five rings (1 m to 4.5 m from the nest), turned every way, so that the wandering
    robots meet them wherever they go."""
    out: list[dict[str, Any]] = []
    for k in range(segments):
        ring = 1.0 + 3.5 * (k % 5) / 4.0
        angle = 2.0 * np.pi * k / max(segments, 1) + 0.7 * (k % 5)
        tilt = angle + 0.9 * (k % 3)
        cx, cy = ring * float(np.cos(angle)), ring * float(np.sin(angle))
        dx, dy = 0.2 * float(np.cos(tilt)), 0.2 * float(np.sin(tilt))
        out.append({"segment": ((cx - dx, cy - dy), (cx + dx, cy + dy)), "thickness": 0.02})
    return out


def _bench_scenario(robots: int, obstacles: int = 0) -> Scenario:
    return Scenario.model_validate(
        {
            "name": "bench",
            "world": {"arena_radius": 5.0, "food": {"distance": 2.0}, "obstacles": bench_obstacles(obstacles)},
            "swarm": {"robots": robots},
            "signals": {
                "nest_gradient": {"gradient": {"source": "at_nest", "relay": "all"}},
                "food_gradient": {"gradient": {"source": "at_food", "relay": "all"}},
            },
            "phases": {"initial": "wander", "wander": {"tree": "wander"}},
        }
    )


def world_step(
    worlds: int, robots: int, *, steps: int = 100, warmup: int = 20, obstacles: int = 0
) -> dict[str, Any]:
    """Mean milliseconds per whole step and per pymunk floor, for ``worlds`` × ``robots`` (in an arena
    with ``obstacles`` wall segments, :func:`bench_obstacles`)."""
    factory: Callable[..., Any] = lambda *a, **k: _Wander()  # noqa: E731
    sim = Simulation(_bench_scenario(robots, obstacles), {"wander": None}, list(range(worlds)), steps=10**9,
                     runner_factory=factory)
    for _ in range(warmup):
        sim.step()
    sim.physics.timed = True
    sim.physics.floor_seconds = 0.0
    t0 = time.perf_counter()
    for _ in range(steps):
        sim.step()
    total = time.perf_counter() - t0
    floor = sim.physics.floor_seconds
    return {
        "worlds": worlds,
        "robots": robots,
        "steps": steps,
        "step_ms": 1e3 * total / steps,
        "floor_ms": 1e3 * floor / steps,
        "ratio": total / floor if floor > 0 else None,
    }


def obstacle_step(worlds: int, robots: int, segments: int, *, steps: int = 100, warmup: int = 20) -> dict[str, Any]:
    """The whole step with ``segments`` obstacle segments over the same step without them.

    Both batches (seeds 0, 1, …; the same wandering robots) are built, warmed up, then stepped in
    turns, ten steps each, so whatever else the machine does meanwhile slows both alike.
    ``ratio`` = step with obstacles / step without.
    """
    factory: Callable[..., Any] = lambda *a, **k: _Wander()  # noqa: E731
    sims = {
        label: Simulation(_bench_scenario(robots, count), {"wander": None}, list(range(worlds)), steps=10**9,
                          runner_factory=factory)
        for label, count in (("plain", 0), ("obstacles", segments))
    }
    for sim in sims.values():
        for _ in range(warmup):
            sim.step()
    seconds = dict.fromkeys(sims, 0.0)
    done = 0
    while done < steps:
        block = min(10, steps - done)
        for label, sim in sims.items():
            t0 = time.perf_counter()
            for _ in range(block):
                sim.step()
            seconds[label] += time.perf_counter() - t0
        done += block
    return {
        "worlds": worlds,
        "robots": robots,
        "segments": segments,
        "steps": steps,
        "step_ms": 1e3 * seconds["obstacles"] / steps,
        "plain_step_ms": 1e3 * seconds["plain"] / steps,
        "ratio": seconds["obstacles"] / seconds["plain"],
    }


def machine() -> dict[str, Any]:
    import os

    return {
        "python": platform.python_version(),
        "platform": platform.platform(),
        "processor": platform.processor() or platform.machine(),
        "cpus": os.cpu_count(),
        "numpy": np.__version__,
    }



# -- executors -------------------------------------------------------------------------------------

PAPER_SCENARIOS: tuple[str, ...] = ("gradient.yaml", "sweeper.yaml", "adaptive.yaml")
"""The paper's three algorithms; their phase trees are what the executor figures tick."""

CHECKPOINTS: tuple[int, ...] = (50, 100, 200, 300)
"""Steps after which the trees are ticked: the gradient algorithm's beacon field grows from the
nest over the first few hundred steps, so early checkpoints see many walkers, later ones few."""


@dataclass(frozen=True)
class TreeCase:
    """One of the paper's phase trees, and the scenario and phase whose states it is ticked on."""

    tree: str
    scenario: LoadedScenario
    phase: str


def scenarios_dir() -> Path:
    """The installed ``swarmbt.scenarios`` folder (the shipped scenario files)."""
    folder = resources.files("swarmbt.scenarios")
    if not isinstance(folder, Path):
        raise SwarmBTError(f"swarmbt.scenarios is not installed as plain files ({folder!r})")
    return folder


def paper_tree_cases(
    folder: Path | None = None, *, robots: int | None = None, library_dir: Path | None = LIBRARY_DIR
) -> list[TreeCase]:
    """Every phase tree of the paper's scenarios, once each, in the order the scenarios name them.

    A tree is ticked on states of the first scenario and phase that run it. Each case's scenario
    starts in that phase (``phases.initial`` overridden), so that the warm-up leaves the robots in
    the states that tree really meets -- beacons and walkers, a sweeping line -- rather than in the
    states of an earlier phase. ``robots`` overrides ``swarm.robots``.
    """
    folder = scenarios_dir() if folder is None else folder
    sized = [] if robots is None else [f"swarm.robots={robots}"]
    cases: list[TreeCase] = []
    seen: set[str] = set()
    with warnings.catch_warnings():
        # starting in a later phase leaves the earlier ones unreachable: true, and beside the point
        warnings.simplefilter("ignore")
        for name in PAPER_SCENARIOS:
            base = load_scenario(folder / name, sized, library_dir=library_dir)
            for phase, spec in base.model.phases.phases.items():
                if spec.tree in seen:
                    continue
                seen.add(spec.tree)
                loaded = load_scenario(folder / name, [*sized, f"phases.initial={phase}"], library_dir=library_dir)
                cases.append(TreeCase(spec.tree, loaded, phase))
    return cases


def _snapshot(bb: Blackboard) -> dict[str, np.ndarray]:
    return {key: bb[key].copy() for key in bb}


def _restore(bb: Blackboard, saved: dict[str, np.ndarray]) -> None:
    for key, col in saved.items():
        bb[key][:] = col


def _state_bytes(bb: Blackboard) -> bytes:
    return b"".join(bb[key].tobytes() for key in sorted(bb))


def _time_ticks(
    runners: dict[ExecutorKind, TreeRunner],
    ticks: dict[ExecutorKind, int],
    ctx: TickContext,
    idx: np.ndarray,
    saved: dict[str, np.ndarray],
    rounds: int,
) -> tuple[dict[ExecutorKind, list[float]], dict[ExecutorKind, list[bytes]]]:
    """Seconds per tick of each runner, each tick from the saved blackboard; and what each of the
    first ``min(ticks)`` ticks returned and left behind (the ticks the executors are compared on).

    The executors take turns: ``rounds`` rounds, each a share of every executor's ticks, so that
    whatever else the machine does meanwhile slows both alike and the ratio stays fair. One
    untimed tick first: the py_trees executor builds each robot's tree on its first tick. Only
    the compared ticks' states are kept: copying the whole blackboard after every tick would
    churn memory between timed ticks, which slowed the batched ones by about 2 % (measured).
    """
    seconds: dict[ExecutorKind, list[float]] = {kind: [] for kind in runners}
    seen: dict[ExecutorKind, list[bytes]] = {kind: [] for kind in runners}
    compared = min(ticks.values())
    clock = time.perf_counter
    for runner in runners.values():
        _restore(ctx.bb, saved)
        runner.tick(ctx, idx)
    for r in range(rounds):
        for kind, runner in runners.items():
            share = ticks[kind] * (r + 1) // rounds - ticks[kind] * r // rounds
            for _ in range(share):
                _restore(ctx.bb, saved)
                t0 = clock()
                out = runner.tick(ctx, idx)
                seconds[kind].append(clock() - t0)
                if len(seen[kind]) < compared:
                    seen[kind].append(out.tobytes() + _state_bytes(ctx.bb))
    return seconds, seen


def executor_tree(
    case: TreeCase,
    worlds: int,
    *,
    checkpoints: Sequence[int] = CHECKPOINTS,
    ticks_batched: int = 100,
    ticks_py_trees: int = 10,
    on_checkpoint: Callable[[], None] | None = None,
) -> dict[str, Any]:
    """Milliseconds per tick of ``case.tree`` for every robot of ``worlds`` worlds, on each executor.

    A batched :class:`~swarmbt.sim.Simulation` (seeds 0, 1, …) steps to each checkpoint; there a
    fresh runner of each executor, built for the same rows, ticks the tree for every robot on the
    simulation's last :class:`TickContext`, every tick from the same saved blackboard, so that both
    executors do exactly the same work, taking turns (:func:`_time_ticks`). The figure per
    checkpoint is the median tick; the tree's figure is the mean over checkpoints. The executors'
    statuses and blackboards are compared tick by tick: a difference raises
    :class:`SwarmBTError`, since the times would not compare like with like. ``on_checkpoint`` is
    called after each checkpoint has been measured (for a progress display).
    """
    loaded = case.scenario
    model = loaded.model
    spec = loaded.trees[case.tree]
    sim = Simulation(model, loaded.trees, list(range(worlds)), steps=10**9)
    idx = np.arange(sim.rows, dtype=np.intp)
    common = min(ticks_batched, ticks_py_trees)
    ticks: dict[ExecutorKind, int] = {"batched": ticks_batched, "py_trees": ticks_py_trees}
    points: list[dict[str, Any]] = []
    for point in sorted(set(checkpoints)):
        while sim.step_count < point:
            sim.step()
        ctx = sim.last_ctx
        if ctx is None:
            raise SwarmBTError("the executor benchmark needs checkpoints after at least one step")
        saved = _snapshot(sim.bb)
        runners = {
            kind: build_runner(kind, spec, rows=sim.rows, tree_name=case.tree, world=sim.world_info) for kind in ticks
        }
        seconds, seen = _time_ticks(runners, ticks, ctx, idx, saved, rounds=max(1, common))
        ms = {kind: 1e3 * float(np.median(seconds[kind])) for kind in ticks}
        _restore(sim.bb, saved)
        if seen["batched"][:common] != seen["py_trees"][:common]:
            raise SwarmBTError(
                f"the executors disagree on tree '{case.tree}' after step {point}: the benchmark is void"
            )
        roles = np.bincount(saved["role"].astype(np.intp), minlength=len(model.swarm.roles))
        points.append(
            {
                "step": point,
                "roles": dict(zip(model.swarm.roles, (int(c) for c in roles), strict=False)),
                "batched_ms": ms["batched"],
                "py_trees_ms": ms["py_trees"],
            }
        )
        if on_checkpoint is not None:
            on_checkpoint()
    b_ms = float(np.mean([p["batched_ms"] for p in points]))
    p_ms = float(np.mean([p["py_trees_ms"] for p in points]))
    return {
        "scenario": model.name,
        "phase": case.phase,
        "worlds": worlds,
        "robots": sim.n,
        "ticks_batched": ticks_batched,
        "ticks_py_trees": ticks_py_trees,
        "batched_ms": b_ms,
        "py_trees_ms": p_ms,
        "speedup": p_ms / b_ms,
        "checkpoints": points,
    }


def executor_batch(
    cases: Sequence[TreeCase],
    worlds: int,
    *,
    on_tree: Callable[[TreeCase], None] | None = None,
    **options: Any,
) -> dict[str, Any]:
    """:func:`executor_tree` for every case; ``speedup`` = total py_trees ms / total batched ms.

    ``on_tree(case)`` is called before each case is measured (for a progress display).
    """
    trees: dict[str, dict[str, Any]] = {}
    for case in cases:
        if on_tree is not None:
            on_tree(case)
        trees[case.tree] = executor_tree(case, worlds, **options)
    b_ms = sum(t["batched_ms"] for t in trees.values())
    p_ms = sum(t["py_trees_ms"] for t in trees.values())
    return {
        "worlds": worlds,
        "robots": next(iter(trees.values()))["robots"] if trees else 0,
        "batched_ms": b_ms,
        "py_trees_ms": p_ms,
        "speedup": p_ms / b_ms if b_ms > 0 else 0.0,
        "trees": trees,
    }


# -- scale ---------------------------------------------------------------------------------------------

SCALE_TREES: tuple[str, ...] = ("gradient", "sweeper")
"""The paper's scenarios whose trees the scale figures run (one phase each)."""


def scaled(robots: int, comm_range: float) -> list[str]:
    """Overrides for one world of ``robots`` with radio range ``comm_range`` (the scenario's own, read
    by :func:`scale_step`): the start cluster spaced 0.3 radio ranges apart (0.45 m at the shipped
    1.5 m range; the shipped 0.09 m would put a thousand robots in one radio range
    of each other), so that a robot hears as many neighbours whatever the range, and the arena
    grown with the swarm, 5 m for the paper's 20 robots, by the square root of the swarm's size."""
    return [f"swarm.robots={robots}", f"swarm.start_spacing={0.3 * comm_range:.6g}",
            f"world.arena_radius={5.0 * (robots / 20) ** 0.5:.1f}"]


def scale_step(
    name: str,
    robots: int,
    *,
    steps: int,
    warmup: int = 5,
    folder: Path | None = None,
    library_dir: Path | None = LIBRARY_DIR,
) -> dict[str, Any]:
    """Mean milliseconds per whole step of one world of scenario ``name`` at ``robots`` robots
    (:func:`scaled`) after ``warmup`` untimed steps, next to pymunk's own step for its bodies in
    the same steps; and the peak resident memory of this process so far, in MiB (``None`` where
    the platform does not say). The warm-up compiles the kernels and makes the first steps'
    allocations; a few hundred steps also carry the world past its start (every robot a walker
    in the cluster), which the large case needs (:attr:`Settings.large_steps`)."""
    folder = scenarios_dir() if folder is None else folder
    comm_range = load_scenario(folder / f"{name}.yaml", [], library_dir=library_dir).model.swarm.comm_range
    loaded = load_scenario(folder / f"{name}.yaml", scaled(robots, comm_range), library_dir=library_dir)
    sim = Simulation(loaded.model, loaded.trees, [0], steps=10**9)
    for _ in range(warmup):
        sim.step()
    sim.physics.timed = True
    sim.physics.floor_seconds = 0.0
    t0, c0 = time.perf_counter(), time.process_time()
    for _ in range(steps):
        sim.step()
    total, cpu = time.perf_counter() - t0, time.process_time() - c0
    return {
        "robots": robots,
        "steps": steps,
        "step_ms": 1e3 * total / steps,
        "floor_ms": 1e3 * sim.physics.floor_seconds / steps,
        "cpu_step_ms": 1e3 * cpu / steps,
        "steps_per_s": steps / total,
        "warmup": warmup,
        "peak_rss_mb": _peak_rss_mb(),
    }


def _peak_rss_mb() -> float | None:
    """This process's peak resident memory, MiB: Linux's ``VmHWM``, which a fresh process starts
    afresh (``getrusage``'s ``ru_maxrss`` survives ``exec`` there, so a spawned child would report its
    parent's peak); ``ru_maxrss`` elsewhere."""
    try:
        with open("/proc/self/status", encoding="ascii") as status:
            for line in status:
                if line.startswith("VmHWM:"):
                    return float(line.split()[1]) / 1024.0
    except OSError:
        pass
    try:
        import resource
    except ImportError:  # not a Unix
        return None
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    return float(peak) / (1024.0 if platform.system() != "Darwin" else 1024.0 * 1024.0)


def _scale_child(job: tuple[str, int, int, int, Path | None, Path | None]) -> dict[str, Any]:
    name, robots, steps, warmup, folder, library_dir = job
    return scale_step(name, robots, steps=steps, warmup=warmup, folder=folder, library_dir=library_dir)


def scale_case(
    robots: int,
    *,
    steps: int,
    warmup: int = 5,
    folder: Path | None = None,
    library_dir: Path | None = LIBRARY_DIR,
) -> dict[str, Any]:
    """:func:`scale_step` for each tree of :data:`SCALE_TREES`, each in a fresh process (so that
    its memory peak is its own world's, not what the benchmarks before it left behind); the
    case's ``peak_rss_mb`` is the larger of the two (the process's resident peak: Linux's
    ``VmHWM``, else ``getrusage`` ``ru_maxrss``; see :func:`_peak_rss_mb`)."""
    out: dict[str, Any] = {"robots": robots, "warmup": warmup}
    peaks = []
    spawn = multiprocessing.get_context("spawn")
    for name in SCALE_TREES:
        with spawn.Pool(1) as pool:
            figures = pool.apply(_scale_child, ((name, robots, steps, warmup, folder, library_dir),))
        out[name] = {key: figures[key] for key in ("step_ms", "floor_ms", "cpu_step_ms", "steps_per_s", "steps")}
        peaks.append(figures["peak_rss_mb"])
    out["peak_rss_mb"] = None if None in peaks else max(peaks)
    return out


# -- occlusion -------------------------------------------------------------------------------------------


def walls_reach(robots: int, spacing: float) -> float:
    """How far from the nest :func:`walls` scatters its walls: a little beyond the rim of the
    hexagonal cluster of ``robots`` spaced ``spacing`` apart."""
    return 1.2 * spacing * (robots / 3.0) ** 0.5


def walls(robots: int, spacing: float, count: int, *, length: float = 1.0) -> list[dict[str, Any]]:
    """``count`` segment obstacles ``length`` long, scattered over the start cluster of ``robots``
    spaced ``spacing`` apart (and a little beyond it), where the robots and their links are: a
    fixed draw, the same every run (the bench's layout, not a world's state)."""
    draw = np.random.default_rng(2010)
    reach = walls_reach(robots, spacing)
    # centres at least a wall's length from the nest, so that no wall touches it
    radius = np.sqrt(draw.uniform((length / reach) ** 2, 1.0, count)) * reach
    where = draw.uniform(0.0, 2.0 * np.pi, count)
    turn = draw.uniform(0.0, np.pi, count)
    cx, cy = radius * np.cos(where), radius * np.sin(where)
    hx, hy = 0.5 * length * np.cos(turn), 0.5 * length * np.sin(turn)
    return [{"segment": [[float(x - u), float(y - v)], [float(x + u), float(y + v)]], "thickness": 0.02}
            for x, y, u, v in zip(cx, cy, hx, hy, strict=True)]


def occlusion_step(
    robots: int,
    segments: int,
    *,
    steps: int,
    warmup: int = 5,
    name: str = "gradient",
    folder: Path | None = None,
    library_dir: Path | None = LIBRARY_DIR,
) -> dict[str, Any]:
    """One world of scenario ``name`` at ``robots`` robots (:func:`scaled`) with ``segments`` walls
    among them (:func:`walls`), stepped with ``swarm.occlusion`` off and on: milliseconds per step
    of each, and ``ratio`` = on / off.

    The two worlds take turns, a step each, so that whatever else the machine does slows both
    alike. Both have the same obstacles; only the radio's occlusion differs (robots pass through
    obstacles or not alike in both).
    """
    folder = scenarios_dir() if folder is None else folder
    comm_range = load_scenario(folder / f"{name}.yaml", [], library_dir=library_dir).model.swarm.comm_range
    sized = scaled(robots, comm_range)
    obstacles = walls(robots, 0.3 * comm_range, segments)
    reach = walls_reach(robots, 0.3 * comm_range)
    placed = [
        f"world.obstacles={json.dumps(obstacles)}",  # JSON is YAML: an ordinary override
        # the robots scattered among the walls (a start cluster may not overlap one), the food
        # beyond them (its ring may not cross one)
        f"swarm.start={json.dumps({'scatter': {'at': [0.0, 0.0], 'radius': reach}})}",
        f"world.food={json.dumps({'distance': 1.2 * reach, 'bearing': 0.0})}",
    ]
    sims = {}
    for mode in ("off", "on"):
        loaded = load_scenario(folder / f"{name}.yaml", [*sized, *placed, f"swarm.occlusion={mode == 'on'}"],
                               library_dir=library_dir)
        sims[mode] = Simulation(loaded.model, loaded.trees, [0], steps=10**9)
    for _ in range(warmup):
        for sim in sims.values():
            sim.step()
    seconds = {mode: 0.0 for mode in sims}
    clock = time.perf_counter
    for _ in range(steps):
        for mode, sim in sims.items():
            t0 = clock()
            sim.step()
            seconds[mode] += clock() - t0
    heard = {mode: len(sim.last_ctx.radio.neighbourhood.links) if sim.last_ctx is not None else 0
             for mode, sim in sims.items()}
    return {
        "robots": robots,
        "segments": segments,
        "steps": steps,
        "off_ms": 1e3 * seconds["off"] / steps,
        "on_ms": 1e3 * seconds["on"] / steps,
        "ratio": (1e3 * seconds["on"] / steps) / (1e3 * seconds["off"] / steps),
        "links_heard": heard,
    }


# -- everything --------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Settings:
    """How much ``run_all`` measures: sizes, checkpoints and repetitions."""

    worlds: int = 100  # worlds of the large batch (the ``100x20`` figures)
    robots: int = 20  # robots per world (the ``…x20`` figures)
    crowd: int = 1000  # robots of the one crowded world (``world_step_1x1000``)
    world_steps: int = 100  # timed steps of the world-step figures at 100 × 20 (more when smaller)
    checkpoints: tuple[int, ...] = CHECKPOINTS
    ticks_small: tuple[int, int] = (200, 30)  # (batched, py_trees) ticks per checkpoint at 1 world
    ticks_large: tuple[int, int] = (40, 5)  # (batched, py_trees) ticks per checkpoint, large batch
    scale: tuple[int, int] = (1000, 10000)  # robots of the one world of each scale figure
    scale_steps: tuple[int, int] = (50, 10)  # timed steps of each
    obstacles: int = 50  # obstacle segments of ``world_step_ratio_obstacles_100x20``
    occlusion: tuple[int, int] = (100, 30)  # (segments, timed steps) of the occlusion figure (robots: scale[0])
    large: int = 0  # robots of the opt-in large world (``scale`` key ``1x100000``); 0: not measured
    large_steps: tuple[int, int] = (300, 10)  # (untimed warm-up, timed) steps of the large world


LARGE_KEY = "1x100000"
"""The ``scale`` key of the opt-in large world (``swarmbt bench --large``), whatever its size."""
LARGE_ROBOTS = MAX_ROBOTS
"""Robots of the large world: the most one world may hold (``swarm.robots``)."""

FULL = Settings()
QUICK = Settings(world_steps=20, checkpoints=(50, 150), ticks_small=(50, 10), ticks_large=(10, 1), scale_steps=(10, 3),
                occlusion=(100, 10))


def run_all(
    quick: bool = False,
    *,
    settings: Settings | None = None,
    folder: Path | None = None,
    library_dir: Path | None = LIBRARY_DIR,
    progress: BenchProgress | None = None,
) -> dict[str, Any]:
    """Every figure of ``swarmbt bench`` as one JSON-able document.

    ``settings`` (default :data:`FULL`, or :data:`QUICK` with ``quick``) sets what is measured;
    ``folder`` and ``library_dir`` where the paper's scenarios and the tree library are read from
    (default: the installed ones); ``progress`` is told how far the measuring has got
    (:data:`BenchProgress`).
    The contract keys keep their names whatever the sizes: ``executor_speedup_1x20`` is one world,
    ``executor_speedup_100x20`` the large batch, ``scale`` has ``1x1000`` and ``1x10000``, and
    ``sizes`` records the sizes really measured.
    """
    s = settings if settings is not None else (QUICK if quick else FULL)
    cases = paper_tree_cases(folder, robots=s.robots, library_dir=library_dir)
    world_sizes = {"1x20": (1, s.robots), "100x20": (s.worlds, s.robots), "1x1000": (1, s.crowd)}
    count = _Count(progress, 2 * len(cases) * len(set(s.checkpoints)) + len(world_sizes) + 2 + len(s.scale)
                   + (1 if s.large else 0))
    small = executor_batch(
        cases, 1, checkpoints=s.checkpoints, ticks_batched=s.ticks_small[0], ticks_py_trees=s.ticks_small[1],
        on_tree=lambda case: count.now(f"executors 1 × {s.robots}: {case.tree}"), on_checkpoint=count.done,
    )
    large = executor_batch(
        cases, s.worlds, checkpoints=s.checkpoints, ticks_batched=s.ticks_large[0], ticks_py_trees=s.ticks_large[1],
        on_tree=lambda case: count.now(f"executors {s.worlds} × {s.robots}: {case.tree}"), on_checkpoint=count.done,
    )
    steps = s.world_steps
    world_steps = {"1x20": steps * 5, "100x20": steps, "1x1000": max(steps // 5, 10)}
    world: dict[str, Any] = {}
    for label, (worlds, robots) in world_sizes.items():
        count.now(f"world step {worlds} × {robots}")
        world[label] = world_step(worlds, robots, steps=world_steps[label])
        count.done()
    count.now(f"world step {s.worlds} × {s.robots} with {s.obstacles} obstacle segments")
    obstacles = obstacle_step(s.worlds, s.robots, s.obstacles, steps=steps)
    count.done()
    scale: dict[str, Any] = {}
    for label, robots, n in zip(("1x1000", "1x10000"), s.scale, s.scale_steps, strict=True):
        count.now(f"scale: one world of {robots} robots")
        scale[label] = scale_case(robots, steps=n, folder=folder, library_dir=library_dir)
        count.done()
    if s.large:
        count.now(f"scale: one world of {s.large} robots, timed after {s.large_steps[0]} steps")
        scale[LARGE_KEY] = scale_case(s.large, steps=s.large_steps[1], warmup=s.large_steps[0], folder=folder,
                                      library_dir=library_dir)
        count.done()
    count.now(f"occlusion: one world of {s.scale[0]} robots, {s.occlusion[0]} walls")
    occlusion = occlusion_step(s.scale[0], s.occlusion[0], steps=s.occlusion[1], folder=folder,
                               library_dir=library_dir)
    count.done()
    from swarmbt.version import __version__

    return {
        "swarmbt": __version__,
        "date": datetime.datetime.now(datetime.UTC).isoformat(timespec="seconds"),
        "quick": quick,
        "machine": machine(),
        "sizes": {
            "1x20": {"worlds": 1, "robots": s.robots},
            "100x20": {"worlds": s.worlds, "robots": s.robots},
            "1x1000": {"worlds": 1, "robots": s.crowd},
            "scale": {"1x1000": {"worlds": 1, "robots": s.scale[0]}, "1x10000": {"worlds": 1, "robots": s.scale[1]},
                      **({LARGE_KEY: {"worlds": 1, "robots": s.large}} if s.large else {})},
            "occlusion": {"worlds": 1, "robots": s.scale[0], "segments": s.occlusion[0]},
        },
        "executor_speedup_1x20": small["speedup"],
        "executor_speedup_100x20": large["speedup"],
        "world_step_ratio_100x20": world["100x20"]["ratio"],
        "world_step_ratio_obstacles_100x20": obstacles["ratio"],
        "world_step_obstacles": obstacles,
        "occlusion_ratio_1x1000": occlusion["ratio"],
        "executor": {"1x20": small, "100x20": large},
        "world_step": world,
        "scale": scale,
        "occlusion": occlusion,
    }


class _Count:
    """Counts the pieces :func:`run_all` has measured and tells ``progress`` (if any) about each."""

    def __init__(self, progress: BenchProgress | None, total: int) -> None:
        self.progress = progress
        self.total = total
        self.finished = 0
        self.doing = ""

    def now(self, doing: str) -> None:
        """A new part starts: report it, with the pieces finished so far."""
        self.doing = doing
        if self.progress is not None:
            self.progress(self.finished, self.total, doing)

    def done(self) -> None:
        """One more piece has been measured."""
        self.finished += 1
        if self.progress is not None:
            self.progress(self.finished, self.total, self.doing)
