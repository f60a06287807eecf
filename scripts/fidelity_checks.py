"""Measure the two fidelity checks that need the whole world's view, not a results database.

    python scripts/fidelity_checks.py nest     # gradient, food 4.5 m: worlds with no nest gradient
    python scripts/fidelity_checks.py turns    # adaptive, food 4.5 m: how far the line really turned
                                               # when the colony gave the sweeper up
    python scripts/fidelity_checks.py reach --seeds 20   # sweeper, food 4.5 m: the line's shape
    python scripts/fidelity_checks.py stall --seeds 20   # sweeper, food 4.5 m: how long a working
                                                         # line stands still

``nest``: the gradient algorithm with the food out of reach, seeds 0–39; at steps 100, 200 and 300,
how many worlds have no robot holding a nest hop count (nothing could bring food home there).

``turns``: the adaptive algorithm with the food out of reach, seeds 0–39; for every world, the
step at which the first robot left the sweeper phase, and how far each puller had really turned
round the nest by then (from the pullers' positions, which no robot knows), against what the
pullers measured (``line_angle``) and what their clocks said (``clock_angle``). The paper's
"swept the world twice" holds when the real turn is at least two.

``reach``: the sweeper alone with the food out of reach, for 12 000 steps; at steps 1000, 2000,
4000, 8000 and 12 000, the line's reach (the farthest robot from the nest), the worlds in which every
robot hears a neighbour, the pullers' nest hop counts, and the largest distance of a robot from the
nest–puller axis (the table of docs/calibration-sweeper.md, "How far the line reaches").

``stall``: the sweeper alone with the food out of reach, steps 300 to 8000; for every world, the
longest its pullers' clocks ran (in turns) without the line moving by the ``progress`` of
``line_stalled`` (``clock_angle − stall_clock``), the margin behind the sweep tree's
``stall_turns``.

Each prints a plain table; ``--seeds N`` changes the number of worlds.
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

import numpy as np

from swarmbt.scenario.loader import load_scenario
from swarmbt.sim import Simulation

ROOT = Path(__file__).resolve().parent.parent


def nest(seeds: int) -> None:
    """Worlds of the gradient algorithm with no nest gradient anywhere, at steps 100, 200, 300."""
    loaded = load_scenario(ROOT / "scenarios/gradient.yaml", ["world.food.distance=4.5"])
    sim = Simulation(loaded.model, loaded.trees, list(range(seeds)), steps=300)
    checks = {100, 200, 300}
    for t in range(1, 301):
        sim.step()
        if t in checks:
            held = sim.bb["nest_gradient"].reshape(sim.worlds, sim.n) > 0
            empty = [int(s) for s, ok in zip(sim.seeds, np.asarray(held.any(axis=1)).tolist(), strict=True) if not ok]
            print(f"step {t}: {len(empty)} of {sim.worlds} worlds without a nest gradient {empty or ''}")


def turns(seeds: int) -> None:
    """Real and measured turns of the line when the adaptive colony gave the sweeper up."""
    loaded = load_scenario(ROOT / "scenarios/adaptive.yaml", ["world.food.distance=4.5"])
    sim = Simulation(loaded.model, loaded.trees, list(range(seeds)))
    n, w = sim.n, sim.worlds
    pullers = np.arange(n - loaded.model.swarm.pullers, n)
    names = list(sim.machine.names)
    sweeper, gradient = names.index("sweeper"), names.index("gradient")
    real = np.zeros((w, len(pullers)))
    previous = np.arctan2(sim.pos[:, pullers, 1], sim.pos[:, pullers, 0])
    gave_up: dict[int, tuple[int, np.ndarray, np.ndarray, np.ndarray]] = {}
    while not sim.done and len(gave_up) < w:
        sim.step()
        phase = sim.bb["phase"].reshape(w, n)
        angle = np.arctan2(sim.pos[:, pullers, 1], sim.pos[:, pullers, 0])
        delta = (angle - previous + math.pi) % (2 * math.pi) - math.pi
        # the line is measured only while the colony sweeps
        sweeping = (phase[:, pullers] == sweeper)
        real += np.where(sweeping, delta, 0.0)
        previous = angle
        for k in range(w):
            row = phase[k]
            if k not in gave_up and not np.all((row == sweeper) | (row == gradient)):
                rows = k * n + pullers
                gave_up[k] = (sim.step_count, real[k] / (2 * math.pi),
                              sim.bb["line_angle"][rows] / (2 * math.pi),
                              sim.bb["clock_angle"][rows] / (2 * math.pi))
    steps = sorted(v[0] for v in gave_up.values())
    med = steps[len(steps) // 2] if steps else 0
    print("seed  gave up at  real turns (pullers)  measured  clock")
    for k in sorted(gave_up):
        step, r, m, c = gave_up[k]
        print(f"{int(sim.seeds[k]):4d}  {step:10d}  {np.array2string(r, precision=2):>20}  "
              f"{np.array2string(m, precision=2)}  {np.array2string(c, precision=2)}")
    if steps:
        # the puller that gave up is the one whose measurement reached the threshold: the larger
        judge = [(v[1][int(np.argmax(v[2]))], v[2].max(), v[3][int(np.argmax(v[2]))]) for v in gave_up.values()]
        real_turns = sorted(float(r) for r, _, _ in judge)
        err_measured = np.array([m - r for r, m, _ in judge])
        err_clock = np.array([c - r for r, _, c in judge])
        print(f"{len(steps)} of {w} worlds gave up; first {steps[0]}, median {med}, first/median "
              f"{steps[0] / med:.2f}")
        print(f"the line had really turned {real_turns[0]:.2f}-{real_turns[-1]:.2f} times (median "
              f"{real_turns[len(real_turns) // 2]:.2f}) at the puller that gave up")
        print(f"error against the real turn: measured {err_measured.mean():+.2f} ± {err_measured.std(ddof=1):.2f}, "
              f"clock {err_clock.mean():+.2f} ± {err_clock.std(ddof=1):.2f} turns")
    print(f"{w - len(steps)} of {w} worlds never gave up (found food in the sweep, or the cap)")


def reach(seeds: int) -> None:
    """The sweeper line's reach, connectedness, puller hop counts and straightness over 12 000 steps."""
    loaded = load_scenario(ROOT / "scenarios/sweeper.yaml", ["world.food.distance=4.5"])
    sim = Simulation(loaded.model, loaded.trees, list(range(seeds)), steps=12000)
    n, w = sim.n, sim.worlds
    rc = loaded.model.swarm.comm_range
    pullers = np.arange(n - loaded.model.swarm.pullers, n)
    print("| step | reach, median (min–max) | every robot hears a neighbour | pullers' nest hop count | "
          "largest offset from the nest–puller axis (median) |")
    for t in range(1, 12001):
        sim.step()
        if t not in (1000, 2000, 4000, 8000, 12000):
            continue
        pos = sim.pos
        far = np.hypot(pos[..., 0], pos[..., 1]).max(axis=1)
        gap = np.hypot(pos[:, :, None, 0] - pos[:, None, :, 0], pos[:, :, None, 1] - pos[:, None, :, 1])
        gap[:, np.arange(n), np.arange(n)] = np.inf
        hearing = int((gap.min(axis=2) <= rc).all(axis=1).sum())
        hops = sim.bb["nest_gradient"].reshape(w, n)[:, pullers]
        tip = pos[:, pullers].mean(axis=1)
        axis = tip / np.linalg.norm(tip, axis=1, keepdims=True)
        offset = np.abs(pos[..., 0] * axis[:, None, 1] - pos[..., 1] * axis[:, None, 0]).max(axis=1)
        print(f"| {t} | {np.median(far):.2f} m ({far.min():.2f}–{far.max():.2f}) | {hearing} of {w} | "
              f"{hops.min()}–{hops.max()} | {np.median(offset):.2f} m |")


def stall(seeds: int) -> None:
    """The longest a working line stood still, in turns of its pullers' clocks, per world."""
    loaded = load_scenario(ROOT / "scenarios/sweeper.yaml", ["world.food.distance=4.5"])
    sim = Simulation(loaded.model, loaded.trees, list(range(seeds)), steps=8000)
    pullers = sim.bb["puller"].astype(bool)
    worst = np.zeros(int(pullers.sum()))
    for t in range(1, 8001):
        sim.step()
        if t > 300:  # the line is forming before that, and its clock barely started
            worst = np.maximum(worst, (sim.bb["clock_angle"] - sim.bb["stall_clock"])[pullers])
    per_world = (worst / (2 * math.pi)).reshape(sim.worlds, -1).max(axis=1)
    print("| seed | longest stand-still (turns of the clock) |")
    print("|---|---|")
    for seed, value in zip(sim.seeds, per_world.tolist(), strict=True):
        print(f"| {seed} | {value:.2f} |")
    print(f"largest {per_world.max():.2f}, median {np.median(per_world):.2f} turns")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("check", choices=["nest", "turns", "reach", "stall"])
    parser.add_argument("--seeds", type=int, default=40)
    args = parser.parse_args()
    {"nest": nest, "turns": turns, "reach": reach, "stall": stall}[args.check](args.seeds)


if __name__ == "__main__":
    main()
