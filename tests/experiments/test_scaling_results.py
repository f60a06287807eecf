"""The scaling study's committed results (docs/data/scaling.csv.gz and its cap-sensitivity points,
docs/data/scaling-caps.csv.gz): the files load, `swarmbt report` redraws the figure from them, and
their boundaries and cap tables are the ones docs/scaling.md and docs/scaling-results.md quote."""

from __future__ import annotations

import importlib.util
from pathlib import Path
from types import ModuleType

from swarmbt.experiments.scaling import scaling
from swarmbt.experiments.store import ResultsStore

from .conftest import REPO, invoke

RESULTS = REPO / "docs" / "data" / "scaling.csv.gz"
CAPS = REPO / "docs" / "data" / "scaling-caps.csv.gz"
IN_PROGRESS = REPO / "docs" / "data" / "scaling-in-progress.csv.gz"
PAGE = REPO / "docs" / "scaling.md"
EXPLAINED = REPO / "docs" / "scaling-results.md"
STUDIED = {20, 50, 100}
"""The sizes docs/scaling.md gives measured boundaries for (200 joins them once its grid is complete)."""


def tables(name: str = "scaling_tables") -> ModuleType:
    spec = importlib.util.spec_from_file_location(name, REPO / "scripts" / f"{name}.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_the_committed_results_hold_every_studied_size_at_twenty_seeds_a_point() -> None:
    with ResultsStore.open(RESULTS) as store:
        rows = store.rows()
    points = scaling(rows)
    sizes = {(p.scenario, p.robots) for p in points}
    assert {(a, n) for a in ("gradient", "sweeper", "adaptive") for n in STUDIED} <= sizes
    for p in points:
        assert len(p.distances) == 11 and min(p.runs) >= 20, (p.scenario, p.robots, p.runs)


def test_the_page_quotes_the_boundaries_the_file_gives() -> None:
    with ResultsStore.open(RESULTS) as store:
        points = scaling(store.iter_rows())
    page = PAGE.read_text(encoding="utf-8")
    lines = tables().boundary_table(points)
    missing = [line for line in lines if line not in page]
    hint = "docs/scaling.md lacks (python scripts/scaling_tables.py docs/data/scaling.csv.gz):\n"
    assert not missing, hint + "\n".join(missing)


def test_the_report_redraws_the_figure_from_the_file(tmp_path: Path) -> None:
    result = invoke("report", str(RESULTS), "--plots", str(tmp_path))
    assert result.exit_code == 0, result.output
    figure = tmp_path / "region_boundaries.png"
    assert figure.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "region boundary against swarm size" in result.output


def test_the_cap_tables_are_the_files() -> None:
    page = EXPLAINED.read_text(encoding="utf-8")
    caps = tables("cap_failures")
    for table in (caps.table(str(RESULTS)), caps.caps_table(str(RESULTS), str(CAPS))):
        missing = [line for line in table.splitlines() if line not in page]
        assert not missing, "docs/scaling-results.md lacks (python scripts/cap_failures.py ...):\n" + "\n".join(missing)


def test_the_files_hold_exactly_the_sweeps_runs() -> None:
    """The committed runs are the shipped sweep's cells, each size complete (a size under way in
    docs/data/scaling-in-progress.csv.gz, its runs the sweep's too): a scenario change that moves a
    content hash shows here, and the study is then to be rerun for it."""
    from swarmbt.experiments.store import ROBOTS_KEY
    from swarmbt.experiments.sweepfile import load_sweep

    sweep_file = REPO / "scenarios" / "scaling-sweep.yaml"
    with ResultsStore.open(RESULTS) as store:
        held = store.done_keys()
    assert held == load_sweep(sweep_file, only={ROBOTS_KEY: sorted(STUDIED)}).keys()
    if IN_PROGRESS.exists():
        with ResultsStore.open(IN_PROGRESS) as store:
            rows = store.rows()
        sizes = sorted({r.grid[ROBOTS_KEY] for r in rows})
        assert not set(sizes) & STUDIED
        wanted = load_sweep(sweep_file, only={ROBOTS_KEY: sizes}).keys()
        got = {(r.scenario_hash, r.seed) for r in rows}
        assert got < wanted, "an in-progress size is complete: run scripts/scaling_export.py"
