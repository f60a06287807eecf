"""Search the constants the paper leaves open for the literal sweeper, judged on shape alone.

    nice -n 10 python scripts/literal_search.py                       # the shipped point, 10 seeds
    nice -n 10 python scripts/literal_search.py --a 1,3.75,15 --rest 0.067,0.5,0.9 --c 0.125,1
    nice -n 10 python scripts/literal_search.py --range 1,1.5 --seeds 20 --steps 13000

Runs ``scenarios/literal/sweeper.yaml`` with the food out of reach (``world.food.distance=4.75``:
nothing is ever found, so the line runs its course and no robot switches to the gradient
algorithm) at every point of a grid over the sweep tree's open constants, all seeds of a point
batched in one ``Simulation``. The objective never names a distance of the paper's table or where
food is found; it asks, from the global view (positions, which no robot reads), whether

1. **the line forms**: some robot touches the nest (the line's root), the farthest robot from the
   nest is at least ``--form`` radio ranges out
   (default 1: the pullers stand beyond direct radio reach of the nest, so the structure needs
   relays) and no robot is farther from the nest–pullers axis than ``--thin`` of that reach (a
   line, not a clump or a 2-D mesh round the nest), at ``--most`` of the checkpoints from
   ``--settle`` on;
2. **it stays connected**: every robot has a radio path (links no longer than the range) to every
   other, at ``--most`` of all checkpoints;
3. **it turns**: each puller's bearing round the nest, unwrapped step by step, has advanced
   anticlockwise (the clock's sense) by at least ``--turns`` full turns by the step cap.

A world *works* when all three hold; a point's score is the number of its worlds that work. The
grid is given as comma-separated lists: ``--a`` (``spring_a``), ``--rest`` (the springs' rest
length b/a in radio ranges; ``spring_b`` = rest × a; or ``--b`` itself), ``--c`` (``clock_c``), ``--base`` and
``--per-hop`` (``clock_period_base``, ``clock_period_per_hop``) and ``--range``
(``swarm.comm_range``, metres). A point stops early once every one of its worlds has already
failed (1) or (2) at more checkpoints than ``--most`` allows: the verdict is the one the full run
would give. The table is markdown, one row a point; ``--extra KEY=VALUE`` adds any further
override to every point. Written up in docs/literal-search.md.
"""

from __future__ import annotations

import argparse
import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from swarmbt.scenario.loader import load_scenario
from swarmbt.sim import Simulation

ROOT = Path(__file__).resolve().parent.parent
SCENARIO = ROOT / "scenarios" / "literal" / "sweeper.yaml"
FOOD_OUT_OF_REACH = "world.food.distance=4.75"
TREE = "phases.sweeper.tree.with"
ANCHOR_MARGIN = 0.01
"""Metres beyond touching the nest that still count as the line's root (a body's contact jitter)."""

# -- the objective: plain functions of positions, so they can be checked on hand-built series ------


def reach_in_ranges(pos: NDArray[np.float64], comm_range: float) -> NDArray[np.float64]:
    """(worlds,): the farthest robot's distance from the nest (the origin), in radio ranges."""
    return np.hypot(pos[..., 0], pos[..., 1]).max(axis=-1) / comm_range


def one_component(pos: NDArray[np.float64], comm_range: float) -> NDArray[np.bool_]:
    """(worlds,): every robot has a radio path to every other (links of at most ``comm_range``)."""
    gap = np.hypot(pos[:, :, None, 0] - pos[:, None, :, 0], pos[:, :, None, 1] - pos[:, None, :, 1])
    link = (gap <= comm_range).astype(np.float64)  # the diagonal is a link to itself
    reached = link[:, 0, :] > 0
    while True:
        grown = np.einsum("wi,wij->wj", reached.astype(np.float64), link) > 0
        if np.array_equal(grown, reached):
            return np.asarray(reached.all(axis=1))
        reached = grown


def offset_in_ranges(pos: NDArray[np.float64], tips: NDArray[np.float64], comm_range: float) -> NDArray[np.float64]:
    """(worlds,): the largest distance of a robot from the line through the nest and the pullers'
    mean position, in radio ranges: small for a line, about its radius for a 2-D mesh or a clump."""
    tip = tips.mean(axis=1)
    norm = np.hypot(tip[:, 0], tip[:, 1])
    axis = tip / np.where(norm > 0, norm, 1.0)[:, None]
    return np.asarray(np.abs(pos[..., 0] * axis[:, None, 1] - pos[..., 1] * axis[:, None, 0]).max(axis=1)) / comm_range


def anchored(pos: NDArray[np.float64], anchor: float) -> NDArray[np.bool_]:
    """(worlds,): some robot is within ``anchor`` metres of the nest's centre (touches the nest)."""
    return np.asarray(np.hypot(pos[..., 0], pos[..., 1]).min(axis=-1) <= anchor)


def is_line(reach: NDArray[np.float64], offset: NDArray[np.float64], rooted: NDArray[np.bool_], form: float,
            thin: float) -> NDArray[np.bool_]:
    """(worlds,): a line stands: rooted at the nest, it reaches ``form`` radio ranges out, and no
    robot is farther from its axis than ``thin`` times that reach (a disc or a clump round the nest
    has an offset about its reach; a clump dragged off the nest is not rooted)."""
    return np.asarray(rooted & (reach >= form) & (offset <= thin * reach))


def bearing_step(previous: NDArray[np.float64], now: NDArray[np.float64]) -> NDArray[np.float64]:
    """How far each bearing round the nest turned (radians, + anticlockwise) between two positions."""
    before = np.arctan2(previous[..., 1], previous[..., 0])
    after = np.arctan2(now[..., 1], now[..., 0])
    return np.asarray((after - before + math.pi) % (2 * math.pi) - math.pi)


@dataclass(frozen=True)
class Rules:
    """The objective's thresholds (the command line's ``--form`` ... ``--turns``) and its clock."""

    steps: int = 13000
    every: int = 250
    settle: int = 1000
    form: float = 1.0
    thin: float = 1 / 3
    most: float = 0.9
    turns: float = 1.0

    def checkpoints(self) -> tuple[int, int]:
        """How many checkpoints a run has in all, and from ``settle`` on."""
        marks = range(self.every, self.steps + 1, self.every)
        return len(marks), sum(1 for t in marks if t >= self.settle)


class Judge:
    """Counts, step by step, what the objective needs for each world of a batch, and judges it.

    Feed it every step's positions (``observe``); ``verdict`` says per world whether the line
    formed, stayed connected and turned; ``hopeless`` whether a world has already failed (1) or (2)
    at more checkpoints than the rules allow, whatever the rest of the run holds.
    """

    def __init__(self, rules: Rules, comm_range: float, anchor: float, start: NDArray[np.float64],
                 pullers: NDArray[np.intp]):
        self.rules, self.comm_range, self.anchor, self.pullers = rules, comm_range, anchor, pullers
        worlds = start.shape[0]
        self.previous = start[:, pullers].copy()
        self.turned = np.zeros((worlds, len(pullers)))
        """(worlds, pullers): unwrapped bearing advance of each puller round the nest, radians."""
        self.checkpoints = self.settled = 0
        self.formed = np.zeros(worlds, np.int64)
        self.connected = np.zeros(worlds, np.int64)
        self.reach: list[NDArray[np.float64]] = []
        self.offset: list[NDArray[np.float64]] = []

    def observe(self, t: int, pos: NDArray[np.float64]) -> None:
        """Take step ``t``'s positions (worlds, robots, 2): the pullers' turn, and a checkpoint."""
        tips = pos[:, self.pullers]
        self.turned += bearing_step(self.previous, tips)
        self.previous = tips.copy()
        if t % self.rules.every:
            return
        self.checkpoints += 1
        far = reach_in_ranges(pos, self.comm_range)
        off = offset_in_ranges(pos, tips, self.comm_range)
        self.reach.append(far)
        self.offset.append(off)
        if t >= self.rules.settle:
            self.settled += 1
            self.formed += is_line(far, off, anchored(pos, self.anchor), self.rules.form, self.rules.thin)
        self.connected += one_component(pos, self.comm_range)

    def hopeless(self) -> NDArray[np.bool_]:
        """(worlds,): already failed (1) or (2), whatever the remaining checkpoints hold."""
        total, settled = self.rules.checkpoints()
        slack = 1 - self.rules.most
        return np.asarray((self.settled - self.formed > slack * settled)
                          | (self.checkpoints - self.connected > slack * total))

    def verdict(self) -> dict[str, NDArray[np.bool_]]:
        """Per world: forms, connected, turns, and works (all three)."""
        forms = self.formed >= self.rules.most * max(self.settled, 1)
        connected = self.connected >= self.rules.most * max(self.checkpoints, 1)
        turned = (self.turned / (2 * math.pi)).min(axis=1) >= self.rules.turns
        return {"forms": forms, "connected": connected, "turns": turned, "works": forms & connected & turned}


def judge_series(series: Sequence[NDArray[np.float64]], comm_range: float, anchor: float, pullers: Sequence[int],
                 rules: Rules) -> dict[str, NDArray[np.bool_]]:
    """Judge a whole series of positions, one (worlds, robots, 2) array a step from step 0."""
    judge = Judge(rules, comm_range, anchor, series[0], np.asarray(pullers, dtype=np.intp))
    for t, pos in enumerate(series[1:], start=1):
        judge.observe(t, pos)
    return judge.verdict()


# -- one grid point ----------------------------------------------------------------------------------


@dataclass(frozen=True)
class Point:
    a: float
    b: float
    c: float
    base: float
    per_hop: float
    comm_range: float

    def overrides(self) -> list[str]:
        return [f"{TREE}.spring_a={self.a!r}", f"{TREE}.spring_b={self.b!r}", f"{TREE}.clock_c={self.c!r}",
                f"{TREE}.clock_period_base={self.base!r}", f"{TREE}.clock_period_per_hop={self.per_hop!r}",
                f"swarm.comm_range={self.comm_range!r}"]


def run_point(point: Point, rules: Rules, seeds: Sequence[int], extra: Sequence[str]) -> tuple[Judge, int, float]:
    """Run every seed of one point; the judge, the step it stopped at, and how many robots a puller
    hears at the end (its springs: the measured part of why a clump holds)."""
    loaded = load_scenario(SCENARIO, [FOOD_OUT_OF_REACH, *point.overrides(), *extra])
    sim = Simulation(loaded.model, loaded.trees, list(seeds), steps=rules.steps)
    pullers = np.arange(sim.n - loaded.model.swarm.pullers, sim.n)
    if tuple(loaded.model.world.nest.at) != (0.0, 0.0):
        raise SystemExit("the objective measures bearings and reach round a nest at the origin")
    touching = loaded.model.world.nest.radius + loaded.model.swarm.body_radius
    judge = Judge(rules, point.comm_range, touching + ANCHOR_MARGIN, sim.pos, pullers)
    t = 0
    while t < rules.steps and not sim.done:
        sim.step()
        t += 1
        judge.observe(t, sim.pos)
        if t % rules.every == 0 and judge.hopeless().all():
            break
    tips = sim.pos[:, pullers]
    gap = np.hypot(tips[:, :, None, 0] - sim.pos[:, None, :, 0], tips[:, :, None, 1] - sim.pos[:, None, :, 1])
    heard = float(((gap <= point.comm_range).sum(axis=2) - 1).mean())
    return judge, t, heard


def floats(text: str) -> list[float]:
    return [float(x) for x in text.split(",") if x.strip()]


def grid(args: argparse.Namespace) -> list[Point]:
    """Every point of the grid; b from ``--b`` if given, else rest x a for each ``--rest``."""
    points = []
    for a, spring, c, base, per_hop, comm_range in itertools.product(
            args.a, args.b or args.rest, args.c, args.base, args.per_hop, args.range):
        points.append(Point(a, spring if args.b else spring * a, c, base, per_hop, comm_range))
    return points


def parse(argv: Sequence[str] | None = None) -> argparse.Namespace:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--a", type=floats, default=[3.75], help="spring_a values")
    p.add_argument("--rest", type=floats, default=[0.25 / 3.75], help="b/a values (rest length in ranges)")
    p.add_argument("--b", type=floats, default=None, help="spring_b values (instead of --rest)")
    p.add_argument("--c", type=floats, default=[0.125], help="clock_c values")
    p.add_argument("--base", type=floats, default=[1000.0], help="clock_period_base values")
    p.add_argument("--per-hop", type=floats, default=[1000.0], help="clock_period_per_hop values")
    p.add_argument("--range", type=floats, default=[1.5], help="swarm.comm_range values (m)")
    p.add_argument("--seeds", type=int, default=10)
    p.add_argument("--seed0", type=int, default=0, help="first seed")
    p.add_argument("--steps", type=int, default=13000, help="step cap (the literal sweeper's)")
    p.add_argument("--every", type=int, default=250, help="steps between checkpoints")
    p.add_argument("--settle", type=int, default=1000, help="first step the line is asked to have formed")
    p.add_argument("--form", type=float, default=1.0, help="least reach that counts as a line, radio ranges")
    p.add_argument("--thin", type=float, default=1 / 3,
                   help="largest offset from the nest-puller axis a line may have, as a share of its reach")
    p.add_argument("--most", type=float, default=0.9, help="share of checkpoints (1) and (2) must hold at")
    p.add_argument("--turns", type=float, default=1.0, help="full turns each puller must make")
    p.add_argument("--extra", action="append", default=[], help="a further KEY=VALUE override")
    return p.parse_args(argv)


def main(argv: Sequence[str] | None = None) -> None:
    args = parse(argv)
    print(f"literal sweeper, food out of reach; seeds {args.seed0}-{args.seed0 + args.seeds - 1}, "
          f"cap {args.steps}, checkpoints every {args.every} (formed from {args.settle}), "
          f"line: reach >= {args.form} range, offset <= {args.thin:.2f} x reach, at {args.most:.0%} of "
          f"checkpoints, turns >= {args.turns}")
    print("| a | b | c | T = base + per hop x hops | range (m) | forms | connected | turns | **works** | "
          "line, share | connected, share | reach (ranges) | offset (ranges) | turns | puller hears | stopped at |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    rules = Rules(args.steps, args.every, args.settle, args.form, args.thin, args.most, args.turns)
    seeds = range(args.seed0, args.seed0 + args.seeds)
    for point in grid(args):
        tally, stopped, heard = run_point(point, rules, seeds, args.extra)
        verdict = tally.verdict()
        reach = np.median(np.stack(tally.reach), axis=0) if tally.reach else np.zeros(1)
        offset = np.median(np.stack(tally.offset), axis=0) if tally.offset else np.zeros(1)
        turned = np.median((tally.turned / (2 * math.pi)).min(axis=1))
        counts = {k: int(v.sum()) for k, v in verdict.items()}
        line_share = np.median(tally.formed) / max(tally.settled, 1)
        connected_share = np.median(tally.connected) / max(tally.checkpoints, 1)
        print(f"| {point.a:g} | {point.b:.4g} | {point.c:g} | {point.base:g} + {point.per_hop:g} | "
              f"{point.comm_range:g} | {counts['forms']} | {counts['connected']} | {counts['turns']} | "
              f"**{counts['works']} of {len(verdict['works'])}** | {line_share:.2f} | {connected_share:.2f} | "
              f"{np.median(reach):.2f} | "
              f"{np.median(offset):.2f} | {turned:.2f} | "
              f"{heard:.1f} | {stopped} |", flush=True)


if __name__ == "__main__":
    main()
