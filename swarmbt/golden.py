"""Golden digests: the state digests every supported machine must reproduce.

``tests/golden/digests.json`` (docs/contracts.md) lists entries ``{"scenario", "seed", "steps", "set",
"state_digest"}``; ``swarmbt run SCENARIO --seed SEED --steps STEPS --set k=v… --json`` must give
each ``state_digest`` on any supported machine. The file is written once by
``scripts/make_golden.py`` and checked by the test suite, on the machine's own CPU dispatch and with
its optional CPU features switched off -- the check that a result does not depend on the CPU.

Entries that share a scenario, a step count and overrides run as one batch of worlds: a world's
digest does not depend on the batch it runs in (that is tested elsewhere), so this only saves
time.
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from swarmbt.scenario.loader import load_scenario
from swarmbt.sim import run_seeds


@dataclass(frozen=True)
class GoldenEntry:
    """One world: a scenario file (relative to the project root), a seed, a step count, overrides."""

    scenario: str
    seed: int
    steps: int
    set: dict[str, Any] = field(default_factory=dict)
    state_digest: str = ""

    def overrides(self) -> list[str]:
        """The ``--set`` strings of ``set``, values written as YAML flow (JSON is YAML)."""
        return [f"{key}={json.dumps(value)}" for key, value in sorted(self.set.items())]

    def to_json(self) -> dict[str, Any]:
        return {"scenario": self.scenario, "seed": self.seed, "steps": self.steps, "set": dict(self.set),
                "state_digest": self.state_digest}


def read_entries(path: Path) -> list[GoldenEntry]:
    """The entries of a golden-digest file."""
    raw = json.loads(Path(path).read_text())
    return [GoldenEntry(e["scenario"], int(e["seed"]), int(e["steps"]), dict(e.get("set", {})), e["state_digest"])
            for e in raw]


def write_entries(path: Path, entries: Iterable[GoldenEntry]) -> None:
    Path(path).write_text(json.dumps([e.to_json() for e in entries], indent=1) + "\n")


def compute(entries: Sequence[GoldenEntry], root: Path) -> list[str]:
    """Each entry's state digest on this machine, in order (scenario paths relative to ``root``)."""
    groups: dict[tuple[str, int, tuple[str, ...]], list[int]] = {}
    for k, e in enumerate(entries):
        groups.setdefault((e.scenario, e.steps, tuple(e.overrides())), []).append(k)
    digests = [""] * len(entries)
    for (scenario, steps, overrides), members in groups.items():
        loaded = load_scenario(root / scenario, list(overrides))
        seeds = [entries[k].seed for k in members]
        results = run_seeds(loaded.model, loaded.trees, seeds, steps=steps)
        for k, result in zip(members, results, strict=True):
            digests[k] = result.state_digest
    return digests


def fingerprint(entries: Iterable[GoldenEntry]) -> str:
    """SHA-256 of the entries' canonical JSON, in a fixed order: the reference trajectories that
    :data:`swarmbt.model_version.MODEL_VERSION` stands for (``GOLDEN_FINGERPRINT`` there)."""
    rows = sorted(json.dumps(e.to_json(), sort_keys=True, separators=(",", ":")) for e in entries)
    return hashlib.sha256("\n".join(rows).encode("utf-8")).hexdigest()
