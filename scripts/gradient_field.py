"""How far the gradient algorithm's beacon field and its walkers reach, per swarm size.

    python scripts/gradient_field.py --robots 20 50 100 --seeds 20

When: explaining the scaling study's gradient boundaries (docs/scaling.md). The √N prediction
assumes the field fills a disc of radius F(N) = r_c·√(N/5) and the boundary grows with it. This
measures, on the study's own settings for each size (arena N/4 m, the gradient's step cap and
``quiet_for``, hop limits) with the food out of every robot's reach (at 0.9 × the arena radius), what
the world holds when the field has frozen: the beacons, the farthest beacon from the nest (the
field's radius), and the farthest any robot came, walkers included. Metrics see the whole world;
the robots do not. Prints one Markdown row per size: medians over the seeds, and the prediction.
"""

from __future__ import annotations

import argparse
import math
import statistics
from collections.abc import Sequence

import numpy as np

import swarmbt.api as api
from swarmbt.experiments.scaling import study_settings as study
from swarmbt.sim import Simulation, run_scenario

SWEEP = "scenarios/scaling-sweep.yaml"

RANGE = 1.5
"""The shipped radio range r_c (m)."""

SECTORS = 36
"""Bearings round the nest, 10° each."""


def study_settings(n: int) -> dict[str, object]:
    """The scaling study's settings for the gradient at ``n`` robots (scenarios/scaling-sweep.yaml), the
    food out of reach."""
    settings: dict[str, object] = dict(study(SWEEP, n, "gradient.yaml"))
    settings["world.food.distance"] = round(0.9 * n / 4, 2)  # 0.9 x the arena's radius, N/4 m
    return settings


class FieldProbe:
    """Per world, the beacons and the farthest beacon and robot from the nest, at the last step."""

    def __init__(self) -> None:
        self.beacons: list[int] = []
        self.field_radius: list[float] = []
        self.farthest: list[float] = []
        self.steps: list[int] = []
        self.sector_reach: list[float] = []

    def attach(self, sim: Simulation) -> None:
        beacon = sim.scenario.swarm.roles.index("beacon")
        nest = np.asarray(sim.scenario.world.nest.at, dtype=float)
        farthest = np.zeros(sim.worlds)
        reach = np.zeros((sim.worlds, SECTORS))
        rows = np.arange(sim.worlds)[:, None]

        def observe(s: Simulation) -> None:
            dx, dy = (s.pos - nest).transpose(2, 0, 1)  # each (worlds, n)
            dist = np.hypot(dx, dy)
            np.maximum(farthest, dist.max(axis=1), out=farthest)
            sector = ((np.arctan2(dy, dx) + np.pi) / (2 * np.pi) * SECTORS).astype(int) % SECTORS
            np.maximum.at(reach, (np.broadcast_to(rows, sector.shape), sector), dist)
            if s.done:
                roles = s.bb["role"].reshape(s.worlds, s.n)
                for w in range(s.worlds):
                    mask = roles[w] == beacon
                    self.beacons.append(int(mask.sum()))
                    self.field_radius.append(float(dist[w][mask].max()) if mask.any() else 0.0)
                    self.farthest.append(float(farthest[w]))
                    self.steps.append(int(s.end_step[w]))
                self.sector_reach.extend(reach.ravel().tolist())

        sim.observe(observe)


def main(argv: Sequence[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--robots", type=int, nargs="+", default=[20, 50, 100])
    parser.add_argument("--seeds", type=int, default=20)
    args = parser.parse_args(argv)
    print("| robots | beacons | field radius (m) | F(N) (m) | farthest robot (m) | sector reach (m) | steps run |")
    print("|---|---|---|---|---|---|---|")
    for n in args.robots:
        loaded = api.load("scenarios/gradient.yaml", set=study_settings(n))
        probe = FieldProbe()
        run_scenario(loaded, seed=0, runs=args.seeds, attach=probe.attach)
        med = statistics.median
        print(f"| {n} | {med(probe.beacons):g} | {med(probe.field_radius):.2f} | {RANGE * math.sqrt(n / 5):.2f} | "
              f"{med(probe.farthest):.2f} | {med(probe.sector_reach):.2f} | {med(probe.steps):g} |")


if __name__ == "__main__":
    main()
