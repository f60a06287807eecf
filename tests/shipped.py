"""The files shipped in ``scenarios/``: runnable scenarios, and sweep files (``*-sweep.yaml``).

``scenarios/include/`` holds fragments that scenarios extend; they are not scenarios themselves.
"""

from __future__ import annotations

from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
SCENARIOS = ROOT / "scenarios"


def sweep_files() -> list[Path]:
    return sorted(p for p in SCENARIOS.rglob("*-sweep.yaml"))


def scenario_files() -> list[Path]:
    """Every runnable scenario: the top level of ``scenarios/`` and its gallery."""
    files = [*SCENARIOS.glob("*.yaml"), *(SCENARIOS / "gallery").glob("*.yaml")]
    return sorted(p for p in files if not p.name.endswith("-sweep.yaml"))
