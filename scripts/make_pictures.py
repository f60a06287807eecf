"""Regenerate every picture used in README.md and docs/ from the shipped scenarios.

    python scripts/make_pictures.py            # writes docs/img/
    python scripts/make_pictures.py --out DIR  # somewhere else

Pictures are never edited by hand: change this script and run it again. Each picture shows one
world (the scenario's own seed) at a step chosen by a rule written below, not by eye, so the
pictures stay meaningful when the scenarios' parameters change:

* ``gradient.png`` -- the gradient scenario when its beacon field reaches farthest from the
  nest, with the nest gradient's hop counts written beside the robots and interpolated;
* ``sweeper.png`` -- the sweeper scenario when its pullers are farthest from the nest (the line
  of beacons from the nest out to the pullers is longest);
* ``adaptive-switch.png`` -- the adaptive scenario coloured by phase, at the first step where the
  swarm is most evenly split between two phases (mid-switch);
* ``adaptive.gif`` -- the adaptive scenario coloured by phase, from the start until 40 steps
  after the last robot made its last switch (both colony-level switches, when they happen).

Needs the plot extra (``pip install 'swarmbt[plot]'``). A script, not library code: it prints
what it writes.
"""

from __future__ import annotations

import argparse
import math
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from swarmbt.scenario.loader import LoadedScenario, load_scenario
from swarmbt.viz import save_animation, save_snapshot, simulate

ROOT = Path(__file__).resolve().parent.parent
SCENARIOS = ROOT / "scenarios"
View = dict[str, Any]
Score = Callable[[View], float]


def load(name: str) -> LoadedScenario:
    return load_scenario(SCENARIOS / f"{name}.yaml")


def best_view(loaded: LoadedScenario, score: Score, *, steps: int, every: int) -> View:
    """The view, among steps 0, every, …, steps, with the highest score (the earliest on ties)."""
    sim = simulate.start(loaded, steps=steps)
    best: View | None = None
    best_score = -math.inf
    for view in simulate.views(sim, steps, every):
        value = score(view)
        if value > best_score:
            best, best_score = view, value
    assert best is not None
    return best


def distance_from_nest(view: View) -> np.ndarray:
    return np.hypot(view["positions"][:, 0], view["positions"][:, 1])


def role_is(view: View, name: str) -> np.ndarray:
    roles = list(view["roles"])
    bb = view["blackboard"]
    return bb["role"] == roles.index(name) if name in roles else np.zeros(len(bb["role"]), dtype=bool)


def beacon_reach(view: View) -> float:
    """How far the beacon field reaches from the nest (walkers still about breaks ties upward)."""
    beacons = role_is(view, "beacon")
    reach = float(distance_from_nest(view)[beacons].max()) if beacons.any() else 0.0
    return reach + (0.001 if role_is(view, "walker").any() else 0.0)


def puller_reach(view: View) -> float:
    """Mean distance of the pullers from the nest: the length of the sweeper's line."""
    pullers = view["blackboard"]["puller"].astype(bool)
    return float(distance_from_nest(view)[pullers].mean()) if pullers.any() else 0.0


def phase_split(view: View) -> float:
    """How evenly the robots are split between two phases: the second-largest phase's head count
    (highest mid-switch; 0 while every robot shares one phase)."""
    counts = np.sort(np.bincount(view["blackboard"]["phase"], minlength=2))
    return float(counts[-2])


def last_switch_step(loaded: LoadedScenario, steps: int) -> int | None:
    """The step the last robot made its last phase switch within ``steps`` (None: nobody switched)."""
    sim = simulate.start(loaded, steps=steps)
    sim.run()
    lasts = [stats.get("last") for stats in sim.results()[0].phases.values()]
    switched = [int(step) for step in lasts if step]
    return max(switched) if switched else None


def write(path: Path) -> None:
    print(f"wrote {path.relative_to(ROOT) if path.is_relative_to(ROOT) else path}")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0] if __doc__ else None)
    parser.add_argument("--out", type=Path, default=ROOT / "docs" / "img", help="folder to write into")
    args = parser.parse_args(argv)
    out: Path = args.out
    out.mkdir(parents=True, exist_ok=True)

    gradient = load("gradient")
    view = best_view(gradient, beacon_reach, steps=600, every=5)
    write(save_snapshot(out / "gradient.png", view, gradient, signal="nest_gradient", contours=True,
                        extent="swarm"))

    sweeper = load("sweeper")
    view = best_view(sweeper, puller_reach, steps=4000, every=20)
    write(save_snapshot(out / "sweeper.png", view, sweeper, signal="nest_gradient", extent="swarm"))

    adaptive = load("adaptive")
    view = best_view(adaptive, phase_split, steps=3000, every=1)
    write(save_snapshot(out / "adaptive-switch.png", view, adaptive, color_by="phase", extent="swarm"))

    settled = last_switch_step(adaptive, steps=6000)
    end = min(6000, (settled or 600) + 40)
    every = max(1, math.ceil(end / 90))
    views = list(simulate.views(simulate.start(adaptive, steps=end), end, every))
    info = save_animation(out / "adaptive.gif", views, adaptive, color_by="phase", extent="swarm", dpi=90,
                          fps=8)
    write(info.path)
    print(f"  {info.frames} frames, steps {info.steps[0]}–{info.steps[-1]} every {every}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
