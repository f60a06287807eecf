"""``swarmbt bench``: how fast this machine steps worlds and ticks the paper's trees.

While it measures, a progress bar with an ETA shows on stderr when stderr is a terminal (never
with ``--json``); the bar is redrawn between timed sections only.
"""

from __future__ import annotations

import dataclasses
from typing import Annotated, Any

import typer
from rich.table import Table
from rich.text import Text

from swarmbt import allocator
from swarmbt import bench as measure
from swarmbt.sim import MAX_BATCH

from . import output
from . import progress as bars
from .options import ROBOTS, DebugOpt, JsonOpt, Limit, checked

WORLDS = Limit(ge=1, le=MAX_BATCH, source="one batch of the simulation")
"""Worlds of the large batch: one batch, so at most as many worlds as the simulation puts in one."""
BENCH_ROBOTS = dataclasses.replace(
    ROBOTS, ge=3, source="the scenario key 'swarm.robots', with room for the paper's 2 pullers"
)
"""Robots per world, as ``swarm.robots``, but at least 3: the paper's scenarios have 2 pullers and
need a robot besides them."""

QuickOpt = Annotated[
    bool,
    typer.Option("--quick", help="Fewer checkpoints, ticks and steps: rougher figures in a fraction of the time."),
]
WorldsOpt = Annotated[
    int,
    typer.Option(
        "--worlds", help=f"Worlds in the large batch, {WORLDS.describe()} (the 100x20 figures).",
        callback=checked(WORLDS),
    ),
]
RobotsOpt = Annotated[
    int,
    typer.Option(
        "--robots", help=f"Robots per world, {BENCH_ROBOTS.describe()} (the …x20 figures).",
        callback=checked(BENCH_ROBOTS),
    ),
]
CrowdOpt = Annotated[
    int,
    typer.Option(
        "--crowd", help=f"Robots of the one crowded world, {BENCH_ROBOTS.describe()} (the 1x1000 world step).",
        callback=checked(BENCH_ROBOTS),
    ),
]

ScaleOpt = Annotated[
    tuple[int, int],
    typer.Option("--scale", help="Robots of the two one-world scale figures (the 1x1000 and 1x10000 keys).", min=3),
]

LargeOpt = Annotated[
    bool,
    typer.Option(
        "--large",
        help=f"Also one world of {measure.LARGE_ROBOTS:,} robots (the 1x100000 key) for each tree, timed "
        "after 300 untimed steps: several minutes more.",
    ),
]

EXECUTOR_TARGETS = {"1x20": 20.0, "100x20": 300.0}
WORLD_STEP_TARGETS = {"1x20": 10.0, "100x20": 1.6}  # whole step / pymunk floor
SCALE_RATIO_TARGETS = {"1x1000": 2.5, "1x10000": 2.0}  # whole step / pymunk floor, each tree
SCALE_MEMORY_TARGET = 1024.0  # MiB at 1 × 10000
LARGE_RATE_TARGET = 3.0  # steps per second at 1 × 100000 (--large), each tree
LARGE_MEMORY_TARGET = 8192.0  # MiB at 1 × 100000
OCCLUSION_TARGET = 2.0  # step with swarm.occlusion over the step without, 1 × 1000 among 100 walls


def _settings(
    quick: bool, worlds: int, robots: int, crowd: int, scale: tuple[int, int], large: bool = False
) -> measure.Settings:
    base = measure.QUICK if quick else measure.FULL
    return dataclasses.replace(base, worlds=worlds, robots=robots, crowd=crowd, scale=scale,
                               large=measure.LARGE_ROBOTS if large else 0)


def _size(doc: dict[str, Any], label: str) -> str:
    s = doc["sizes"][label]
    return f"{s['worlds']} × {s['robots']}"


def _verdict(value: float | None, target: float, *, at_most: bool = False) -> Text:
    if value is None:
        return Text("—", style="dim")
    ok = value <= target if at_most else value >= target
    return Text("meets target" if ok else "misses target", style="green" if ok else "red")


def _executor_table(doc: dict[str, Any]) -> Table:
    table = Table(title="executors: ms per tick of every robot (batched vs py_trees)")
    table.add_column("tree", style="bold cyan", no_wrap=True)
    for label in ("1x20", "100x20"):
        size = _size(doc, label)
        table.add_column(f"{size} batched", justify="right")
        table.add_column(f"{size} py_trees", justify="right")
        table.add_column(f"{size} speedup", justify="right", style="bold")
    small, large = doc["executor"]["1x20"], doc["executor"]["100x20"]
    for tree, s in small["trees"].items():
        big = large["trees"][tree]
        table.add_row(
            tree,
            f"{s['batched_ms']:.3f}", f"{s['py_trees_ms']:.2f}", f"{s['speedup']:.1f}×",
            f"{big['batched_ms']:.3f}", f"{big['py_trees_ms']:.1f}", f"{big['speedup']:.1f}×",
        )
    table.add_row(
        Text("all (total)", style="bold"),
        f"{small['batched_ms']:.3f}", f"{small['py_trees_ms']:.2f}", f"{small['speedup']:.1f}×",
        f"{large['batched_ms']:.3f}", f"{large['py_trees_ms']:.1f}", f"{large['speedup']:.1f}×",
    )
    return table


def _world_table(doc: dict[str, Any]) -> Table:
    table = Table(title="world step: ms per step, next to pymunk's own step (the floor)")
    table.add_column("batch", style="bold cyan", no_wrap=True)
    table.add_column("step ms", justify="right")
    table.add_column("floor ms", justify="right")
    table.add_column("step / floor", justify="right", style="bold")
    for label, w in doc["world_step"].items():
        ratio = w["ratio"]
        table.add_row(_size(doc, label), f"{w['step_ms']:.3f}", f"{w['floor_ms']:.3f}",
                      "—" if ratio is None else f"{ratio:.2f}")
    return table


def _scale_table(doc: dict[str, Any]) -> Table:
    table = Table(title="scale: one world, the paper's trees, next to pymunk's own step")
    table.add_column("world", style="bold cyan", no_wrap=True)
    table.add_column("tree", no_wrap=True)
    table.add_column("step ms", justify="right")
    table.add_column("floor ms", justify="right")
    table.add_column("step / floor", justify="right", style="bold")
    table.add_column("steps/s", justify="right")
    table.add_column("peak MiB", justify="right")
    for case in doc["scale"].values():
        peak = case["peak_rss_mb"]
        for tree in measure.SCALE_TREES:
            t = case[tree]
            table.add_row(f"1 × {case['robots']}", tree, f"{t['step_ms']:.1f}", f"{t['floor_ms']:.1f}",
                          f"{t['step_ms'] / t['floor_ms']:.2f}" if t["floor_ms"] > 0 else "—",
                          f"{t['steps_per_s']:.1f}", "—" if peak is None else f"{peak:.0f}")
    return table


def summary_table(doc: dict[str, Any]) -> Table:
    """The contract figures of a ``bench --json`` document beside their targets (also printed by
    ``benchmarks/run_bench.py``)."""
    table = Table(title="contract figures", show_header=True)
    table.add_column("key", style="bold")
    table.add_column("measured", justify="right")
    table.add_column("target", justify="right")
    table.add_column("")
    for label, target in EXECUTOR_TARGETS.items():
        key = f"executor_speedup_{label}"
        table.add_row(key, f"{doc[key]:.1f}×", f"≥ {target:.0f}×", _verdict(doc[key], target))
    for label, target in WORLD_STEP_TARGETS.items():
        ratio = doc["world_step"][label]["ratio"]
        table.add_row(f"world_step_ratio_{label}", "—" if ratio is None else f"{ratio:.2f}", f"≤ {target:g}",
                      _verdict(ratio, target, at_most=True))
    for size, target in SCALE_RATIO_TARGETS.items():
        for tree in measure.SCALE_TREES:
            t = doc["scale"][size][tree]
            value = t["step_ms"] / t["floor_ms"] if t["floor_ms"] > 0 else None
            table.add_row(f"scale {size} {tree}: step / floor", "—" if value is None else f"{value:.2f}",
                          f"≤ {target:g}", _verdict(value, target, at_most=True))
    big = doc["scale"]["1x10000"]
    occluded = doc["occlusion_ratio_1x1000"]
    table.add_row("occlusion_ratio_1x1000", f"{occluded:.2f}", f"≤ {OCCLUSION_TARGET:.0f}",
                  _verdict(occluded, OCCLUSION_TARGET, at_most=True))
    peak = big["peak_rss_mb"]
    table.add_row("scale 1x10000: peak MiB", "—" if peak is None else f"{peak:.0f}", f"≤ {SCALE_MEMORY_TARGET:.0f}",
                  _verdict(peak, SCALE_MEMORY_TARGET, at_most=True))
    huge = doc["scale"].get(measure.LARGE_KEY)
    if huge is not None:
        for tree in measure.SCALE_TREES:
            rate = huge[tree]["steps_per_s"]
            table.add_row(f"scale {measure.LARGE_KEY} {tree}: steps/s", f"{rate:.1f}", f"≥ {LARGE_RATE_TARGET:.0f}",
                          _verdict(rate, LARGE_RATE_TARGET))
        peak = huge["peak_rss_mb"]
        table.add_row(f"scale {measure.LARGE_KEY}: peak MiB", "—" if peak is None else f"{peak:.0f}",
                      f"≤ {LARGE_MEMORY_TARGET:.0f}", _verdict(peak, LARGE_MEMORY_TARGET, at_most=True))
    return table


def bench(
    as_json: JsonOpt = False,
    quick: QuickOpt = False,
    worlds: WorldsOpt = 100,
    robots: RobotsOpt = 20,
    crowd: CrowdOpt = 1000,
    scale: ScaleOpt = (1000, 10000),
    large: LargeOpt = False,
    debug: DebugOpt = False,
) -> None:
    """Measure this machine: world steps, and the paper's trees on both executors.

    Ticks every phase tree of the gradient, sweeper and adaptive scenarios for every robot, on
    states reached after 50 to 300 steps, with the batched executor and with the py_trees executor
    (same states, same run); and times whole world steps for 1 × 20, 100 × 20 and 1 × 1000 robots
    next to pymunk's own step; and one world of 1,000 and of 10,000 robots running the gradient
    and sweeper trees, with the peak memory (`scale`); and that 1,000-robot gradient world among 100
    walls with `swarm.occlusion` on over off (`occlusion_ratio_1x1000`). `executor_speedup_1x20` and
    `executor_speedup_100x20` are total py_trees time over total batched time. The full run takes
    a few minutes; `--quick` rougher figures in less. The contract keys keep their names whatever
    `--worlds`, `--robots`, `--crowd` or `--scale` say; `sizes` in the JSON records what was measured.
    `--large` adds one world of 100,000 robots for each tree (`scale` key `1x100000`): steps a
    second after 300 untimed steps (past the start cluster), and the peak resident memory.

    The large worlds are measured with the C allocator keeping freed memory for the next step
    (as `swarmbt run` runs them); SWARMBT_KEEP_FREED_MEMORY=0 measures them without.

    Example: `swarmbt bench --json > bench.json`
    """
    settings = _settings(quick, worlds, robots, crowd, scale, large)
    allocator.for_large_worlds(max(settings.robots, settings.crowd, *settings.scale))
    if as_json:
        output.print_json(measure.run_all(quick, settings=settings))
        return
    with bars.bar("measuring", "pieces", enabled=bars.wanted()) as shown:
        progress = None if shown is None else (lambda done, total, doing: shown.update(done, total, doing))
        doc = measure.run_all(quick, settings=settings, progress=progress)
    console = output.out()
    m = doc["machine"]
    console.print(
        Text(
            f"swarmbt {doc['swarmbt']} · Python {m['python']} · numpy {m['numpy']} · {m['cpus']} CPUs · "
            f"{m['platform']}{' · quick' if doc['quick'] else ''}",
            style="dim",
        )
    )
    console.print(_executor_table(doc))
    console.print(_world_table(doc))
    console.print(_scale_table(doc))
    console.print(summary_table(doc))
