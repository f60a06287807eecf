"""Write (or check) the golden state digests of tests/golden/digests.json.

    python scripts/make_golden.py           # recompute every entry on this machine and write the file
    python scripts/make_golden.py --check   # recompute and compare; exit 1 on any difference

The entries are chosen here, not by hand in the file: every shipped scenario, three seeds each, for
long enough that each algorithm does what it is for (the gradient finds food and carries it home,
the line forms and sweeps, adaptive leaves the gradient phase). Rewrite the file only when a change
is meant to change results, and say so in the commit.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from swarmbt.golden import GoldenEntry, compute, fingerprint, read_entries, write_entries
from swarmbt.model_version import GOLDEN_FINGERPRINT, MODEL_VERSION

ROOT = Path(__file__).resolve().parent.parent
FILE = ROOT / "tests" / "golden" / "digests.json"
SEEDS = (0, 1, 2)
# scenario -> (steps, overrides): food near enough to matter within the steps
PLAN: dict[str, tuple[int, dict[str, object]]] = {
    "scenarios/gradient.yaml": (1500, {"world.food.distance": 1.0}),
    "scenarios/sweeper.yaml": (2500, {"world.food.distance": 2.0}),
    "scenarios/random_walk.yaml": (1500, {"world.food.distance": 1.5}),
    "scenarios/adaptive.yaml": (2500, {"world.food.distance": 2.0}),
    "scenarios/gallery/gradient_then_random_walk.yaml": (1500, {}),
    "scenarios/gallery/search_then_recruit.yaml": (1500, {}),
    "scenarios/gallery/rectangle_corner_nest.yaml": (400, {}),
    "scenarios/gallery/recruit_when_carrying.yaml": (1500, {}),
    "scenarios/gallery/two_finite_sources.yaml": (1500, {}),
    "scenarios/gallery/switch_back_when_food_runs_out.yaml": (800, {}),
    "scenarios/gallery/ping_pong_fixed.yaml": (800, {}),
    "scenarios/gallery/wall_between_nest_and_food.yaml": (600, {}),
}


def planned() -> list[GoldenEntry]:
    return [GoldenEntry(s, seed, steps, dict(overrides)) for s, (steps, overrides) in PLAN.items() for seed in SEEDS]


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true", help="compare with the file instead of writing it")
    args = parser.parse_args()
    if args.check:
        entries = read_entries(FILE)
        got = compute(entries, ROOT)
        bad = [(e, g) for e, g in zip(entries, got, strict=True) if e.state_digest != g]
        for e, g in bad:
            print(f"differs: {e.scenario} seed {e.seed} steps {e.steps} {e.set}: {g} != {e.state_digest}")
        print(f"{len(entries) - len(bad)} of {len(entries)} golden digests reproduced")
        return 1 if bad else 0
    before = {_key(e): e.state_digest for e in read_entries(FILE)} if FILE.exists() else {}
    entries = planned()
    digests = compute(entries, ROOT)
    done = [GoldenEntry(e.scenario, e.seed, e.steps, e.set, d) for e, d in zip(entries, digests, strict=True)]
    write_entries(FILE, done)
    print(f"wrote {len(done)} golden digests to {FILE.relative_to(ROOT)}")
    moved = [e for e in done if _key(e) in before and before[_key(e)] != e.state_digest]
    if moved:
        print(f"{len(moved)} existing digests changed: trajectories moved, so raise MODEL_VERSION "
              f"(now {MODEL_VERSION}) in swarmbt/model_version.py")
    if fingerprint(done) != GOLDEN_FINGERPRINT:
        print(f"set GOLDEN_FINGERPRINT in swarmbt/model_version.py to {fingerprint(done)}")
    return 0


def _key(e: GoldenEntry) -> str:
    return f"{e.scenario} {e.seed} {e.steps} {sorted(e.set.items())}"


if __name__ == "__main__":
    sys.exit(main())
