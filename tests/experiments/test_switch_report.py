"""Switch synchrony: the ``switches`` column, databases made before it, and the report's table."""

from __future__ import annotations

import csv
import json
import sqlite3
from pathlib import Path
from typing import Any

import pytest

from swarmbt.experiments.report import build_report, median, nearest_rank
from swarmbt.experiments.store import COLUMNS, ResultsStore, RunRow

from .conftest import REPO, invoke
from .rows import database_of, run_row

ADAPTIVE = REPO / "scenarios" / "adaptive.yaml"
DISTANCE = "world.food.distance"


def switch(
    source: str, target: str, first: int, spread: int, *, robots: int = 20, left: int = 0, parts: int = 1,
    slowest: int | None = None, never: int = 0,
) -> dict[str, Any]:
    """One ``switches`` entry; ``slowest`` gives it contact figures (its latency's max), as recorded
    since they were measured."""
    entry = {"from": source, "to": target, "first": first, "last": first + spread, "spread": spread,
             "robots": robots, "left_behind": left, "components": parts}
    if slowest is not None:
        entry |= {"contact_latency": {"median": 0.0, "p95": slowest, "max": slowest}, "never_contacted": never}
    return entry


def run(seed: int, distance: float, switches: list[dict[str, Any]] | None, *, scenario: str = "adaptive") -> RunRow:
    return run_row(sweep="sync", scenario=scenario, scenario_file=f"{scenario}.yaml",
                   scenario_hash=f"{scenario}-{distance}".ljust(64, "0"), grid={DISTANCE: distance},
                   food_distance=distance, seed=seed, switches=switches)


def g2s(first: int, spread: int, *, left: int = 0, parts: int = 1, slowest: int | None = None,
        never: int = 0) -> dict[str, Any]:
    return switch("gradient", "sweeper", first, spread, left=left, parts=parts, slowest=slowest, never=never)


KNOWN = [
    # adaptive at 1 m: five worlds switch to the sweeper (spreads 0, 5, 20, 21, 100), one does not,
    # and one run has no switches recorded; all but the 100-step one have contact figures
    run(0, 1.0, [g2s(70, 0, slowest=0)]),
    run(1, 1.0, [g2s(80, 5, slowest=4)]),
    run(2, 1.0, [g2s(90, 20, left=2, slowest=12, never=2)]),
    run(3, 1.0, [g2s(60, 21, parts=2, slowest=3, never=1)]),
    run(4, 1.0, [g2s(75, 100, left=7)]),
    run(5, 1.0, []),
    run(6, 1.0, None),
    # adaptive at 2 m: both switch to the sweeper (spreads 3 and 40), one then to random walk
    run(0, 2.0, [g2s(50, 3, parts=3)]),
    run(1, 2.0, [g2s(55, 40, left=1), switch("sweeper", "random_walk", 300, 12)]),
    # a single-phase algorithm never switches
    run(0, 1.0, [], scenario="gradient"),
    run(1, 1.0, [], scenario="gradient"),
]


def entry(doc: dict[str, Any], scenario: str, source: str, target: str, distance: float | None) -> dict[str, Any]:
    found = [
        e for e in doc["switches"]
        if (e["scenario"], e["from"], e["to"], e["food_distance"]) == (scenario, source, target, distance)
    ]
    assert len(found) == 1, doc["switches"]
    return found[0]


@pytest.fixture
def known_db(tmp_path: Path) -> Path:
    return database_of(tmp_path / "known.sqlite", KNOWN)


def cells(line: str) -> list[str]:
    """The cells of one body row of a printed table (none for any other line)."""
    if not line.startswith("│"):
        return []
    return [c.strip() for c in line.strip().strip("│").split("│")]


def drop_switches(db: Path) -> None:
    """Turn ``db`` into a database of the layout before switches were recorded."""
    conn = sqlite3.connect(db)
    conn.execute("ALTER TABLE runs DROP COLUMN switches")
    conn.commit()
    conn.close()


def has_switches_column(db: Path) -> bool:
    conn = sqlite3.connect(db)
    try:
        return any(r[1] == "switches" for r in conn.execute("PRAGMA table_info(runs)"))
    finally:
        conn.close()


# -- the column ------------------------------------------------------------------------------------------


def test_switches_round_trip_through_the_database_and_its_exports(known_db: Path, tmp_path: Path) -> None:
    assert COLUMNS[-6:] == ("switches", "faults", "settling", "phase_changes", "stopped_by", "food")
    with ResultsStore.open(known_db) as store:
        assert store.rows() == KNOWN  # a list, an empty list and None each come back as they went in
        assert store.export_csv(tmp_path / "runs.csv") == len(KNOWN)
    with (tmp_path / "runs.csv").open(newline="") as fh:
        lines = list(csv.DictReader(fh))
    assert tuple(lines[0]) == COLUMNS
    assert json.loads(lines[0]["switches"]) == KNOWN[0].switches
    assert lines[5]["switches"] == "[]" and lines[6]["switches"] == ""


def test_parquet_export_has_switches_as_text(known_db: Path, tmp_path: Path) -> None:
    pq = pytest.importorskip("pyarrow.parquet")
    with ResultsStore.open(known_db) as store:
        assert store.export_parquet(tmp_path / "runs.parquet") == len(KNOWN)
    column = pq.read_table(tmp_path / "runs.parquet").column("switches").to_pylist()
    assert json.loads(column[0]) == KNOWN[0].switches and column[5] == "[]" and column[6] is None


def test_an_old_layout_database_is_read_as_it_is_and_gains_the_column_when_written(
    known_db: Path, tmp_path: Path
) -> None:
    drop_switches(known_db)
    with ResultsStore.open(known_db) as store:
        rows = store.rows()
        assert [r.switches for r in rows] == [None] * len(KNOWN)
        assert store.export_csv(tmp_path / "old.csv") == len(KNOWN)
        if _has_pyarrow():
            assert store.export_parquet(tmp_path / "old.parquet") == len(KNOWN)
    with (tmp_path / "old.csv").open(newline="") as fh:
        assert {r["switches"] for r in csv.DictReader(fh)} == {""}
    assert not has_switches_column(known_db)  # reading leaves the file as it is

    with ResultsStore.open(known_db) as store:  # opened for reading, but written to: the insert adds it
        assert store.insert([run(7, 1.0, [g2s(10, 4)])]) == 1
        assert [r.switches for r in store.rows()][-2:] == [None, [g2s(10, 4)]]
    assert has_switches_column(known_db)


def _has_pyarrow() -> bool:
    try:
        import pyarrow  # noqa: F401
    except ImportError:
        return False
    return True


# -- the aggregation -------------------------------------------------------------------------------------


def test_median_and_nearest_rank_percentile() -> None:
    assert median([]) is None and nearest_rank([], 95) is None
    assert median([3, 1, 2]) == 2 and median([4, 1, 3, 2]) == 2.5
    assert nearest_rank(list(range(1, 21)), 95) == 19  # ceil(0.95 · 20) = 19th
    assert nearest_rank(list(range(1, 22)), 95) == 20  # ceil(0.95 · 21) = 20th
    assert nearest_rank([7], 95) == 7 and nearest_rank([5, 1], 50) == 1 and nearest_rank([5, 1], 0) == 1


def test_synchrony_of_known_spreads() -> None:
    doc = build_report(KNOWN).to_json()
    assert doc["switches_unrecorded"] == 1
    assert [(e["scenario"], e["from"], e["to"], e["food_distance"]) for e in doc["switches"]] == [
        ("adaptive", "gradient", "sweeper", 1.0),
        ("adaptive", "gradient", "sweeper", 2.0),
        ("adaptive", "gradient", "sweeper", None),
        ("adaptive", "sweeper", "random_walk", 1.0),
        ("adaptive", "sweeper", "random_walk", 2.0),
        ("adaptive", "sweeper", "random_walk", None),
    ]  # gradient never switches: no entry
    keys = {"scenario", "from", "to", "food_distance", "recorded", "worlds", "median_spread", "p95_spread",
            "within_20", "share_within_20", "left_behind_worlds", "split_worlds", "late_split_worlds",
            "within_30", "share_within_30", "share_within_20_or_split", "contact_worlds", "median_latency",
            "p95_latency", "unreached_worlds", "late_unreached_worlds", "share_within_20_or_unreached"}
    assert all(set(e) == keys for e in doc["switches"])

    near = entry(doc, "adaptive", "gradient", "sweeper", 1.0)
    assert (near["recorded"], near["worlds"]) == (6, 5)  # the run without switches recorded is left out
    assert (near["median_spread"], near["p95_spread"]) == (20, 100)  # p95: ceil(0.95 · 5) = 5th of 5
    assert (near["within_20"], near["share_within_20"], near["left_behind_worlds"]) == (3, 0.6, 2)
    assert (near["split_worlds"], near["late_split_worlds"]) == (1, 1)  # the 21-step world was split
    assert (near["within_30"], near["share_within_30"]) == (4, 0.8)  # 0 5 20 21 ≤ 30; 100 is not
    assert near["share_within_20_or_split"] == 0.8  # 3 within 20, and the 21-step world was split
    # contact figures: four worlds (the 100-step one predates them); slowest robots 0 4 12 3
    assert (near["contact_worlds"], near["median_latency"], near["p95_latency"]) == (4, 3.5, 12)
    assert (near["unreached_worlds"], near["late_unreached_worlds"]) == (2, 1)  # the 21-step one is late
    assert near["share_within_20_or_unreached"] == 1.0  # 3 of 4 within 20, the 4th left robots unreached

    far = entry(doc, "adaptive", "gradient", "sweeper", 2.0)
    assert (far["recorded"], far["worlds"], far["median_spread"], far["p95_spread"]) == (2, 2, 21.5, 40)
    assert (far["within_20"], far["share_within_20"], far["left_behind_worlds"]) == (1, 0.5, 1)
    assert (far["contact_worlds"], far["median_latency"], far["share_within_20_or_unreached"]) == (0, None, None)

    every = entry(doc, "adaptive", "gradient", "sweeper", None)  # spreads 0 3 5 20 21 40 100
    assert (every["recorded"], every["worlds"], every["median_spread"], every["p95_spread"]) == (8, 7, 20, 100)
    assert (every["within_20"], every["share_within_20"], every["left_behind_worlds"]) == (4, 4 / 7, 3)
    assert (every["split_worlds"], every["late_split_worlds"]) == (2, 1)  # the 3-step world was split too
    assert every["within_30"] == 5 and every["share_within_20_or_split"] == 5 / 7

    never = entry(doc, "adaptive", "sweeper", "random_walk", 1.0)
    assert never == {**never, "recorded": 6, "worlds": 0, "median_spread": None, "p95_spread": None,
                     "within_20": 0, "share_within_20": None, "left_behind_worlds": 0, "split_worlds": 0,
                     "late_split_worlds": 0}
    once = entry(doc, "adaptive", "sweeper", "random_walk", None)
    assert (once["worlds"], once["median_spread"], once["p95_spread"], once["share_within_20"]) == (1, 12, 12, 1.0)


def test_contact_figures_are_kept_in_the_database_and_older_entries_read_as_not_measured(known_db: Path) -> None:
    with ResultsStore.open(known_db) as store:
        stored = {(r.food_distance, r.seed): r.switches for r in store.rows() if r.scenario == "adaptive"}
    (slow,) = stored[(1.0, 2)] or []
    assert (slow["contact_latency"], slow["never_contacted"]) == ({"median": 0.0, "p95": 12, "max": 12}, 2)
    (older,) = stored[(1.0, 4)] or []
    assert "contact_latency" not in older and "never_contacted" not in older


def test_report_prints_one_synchrony_table_per_switching_algorithm(known_db: Path) -> None:
    doc = json.loads(invoke("report", str(known_db), "--json").stdout)
    assert doc["switches"] == build_report(KNOWN).to_json()["switches"]

    result = invoke("report", str(known_db))
    assert result.exit_code == 0, result.stderr
    text = result.stdout
    assert "adaptive: switch synchrony" in text and "gradient: switch synchrony" not in text
    assert "gradient → sweeper" in text and "sweeper → random_walk" in text
    assert "95th pct spread" in text and "spread ≤ 20" in text and "spread ≤ 30" in text
    assert "contact latency" in text and "never contacted" in text
    rows = [cells(line) for line in text.splitlines() if len(cells(line)) == 13]
    assert rows[0] == ["gradient → sweeper", "1", "5", "6", "20", "100", "60%", "80%", "3.5 / 12", "2 (1)",
                       "100%", "2", "1 (1)"]
    assert rows[1][8:11] == ["—", "—", "—"]  # at 2 m no switch has contact figures
    assert rows[2] == ["", "all", "7", "8", "20", "100", "57%", "71%", "3.5 / 12", "2 (1)", "100%", "3", "2 (1)"]
    assert rows[3] == ["sweeper → random_walk", "1", "0", "6", "—", "—", "—", "—", "—", "—", "—", "0", "0 (0)"]
    assert len(rows) == 6
    assert "switch synchrony: not recorded for 1 run (made before swarmbt recorded switches)" in text


# -- a real sweep ----------------------------------------------------------------------------------------


SWEEP_DISTANCE, SWEEP_STEPS = 4.5, 700  # far food: the gradient phase ends within these steps


def write_sweep(folder: Path, *, seeds: int) -> Path:
    path = folder / f"sync-{seeds}.yaml"
    path.write_text(
        f"name: sync\nscenarios: [{json.dumps(str(ADAPTIVE))}]\nseeds: {seeds}\nsteps: {SWEEP_STEPS}\n"
        f"grid:\n  {DISTANCE}: [{SWEEP_DISTANCE}]\n"
    )
    return path


@pytest.mark.slow
def test_a_real_sweep_reports_its_switches_and_an_old_database_resumes(tmp_path: Path) -> None:
    db = tmp_path / "sync.sqlite"
    result = invoke("sweep", str(write_sweep(tmp_path, seeds=2)), "--db", str(db), "--workers", "1")
    assert result.exit_code == 0, result.output
    with ResultsStore.open(db) as store:
        rows = store.rows()
    assert all(r.switches is not None for r in rows)
    switched = [r for r in rows if r.switches]
    assert switched, f"no world switched within {SWEEP_STEPS} steps"
    doc = json.loads(invoke("report", str(db), "--json").stdout)
    assert doc["switches_unrecorded"] == 0
    g = entry(doc, "adaptive", "gradient", "sweeper", None)
    assert entry(doc, "adaptive", "gradient", "sweeper", SWEEP_DISTANCE) == {**g, "food_distance": SWEEP_DISTANCE}
    taken = [s for r in switched for s in r.switches or () if (s["from"], s["to"]) == ("gradient", "sweeper")]
    spreads = sorted(s["spread"] for s in taken)
    assert (g["recorded"], g["worlds"], g["p95_spread"]) == (2, len(spreads), spreads[-1])
    assert g["median_spread"] == median(spreads)
    assert g["within_20"] == sum(1 for v in spreads if v <= 20)
    assert g["left_behind_worlds"] == sum(1 for s in taken if s["left_behind"] > 0)
    assert "adaptive: switch synchrony" in invoke("report", str(db)).stdout

    # the same database as swarmbt made it before switches were recorded
    drop_switches(db)
    doc = json.loads(invoke("report", str(db), "--json").stdout)
    assert doc["runs"] == 2 and doc["switches"] == [] and doc["switches_unrecorded"] == 2
    text = invoke("report", str(db)).stdout
    assert "switch synchrony: not recorded for 2 runs" in text and "adaptive: switch synchrony" not in text
    assert not has_switches_column(db)

    # resuming adds the column and records the new run's switches; the old runs stay not recorded
    result = invoke("sweep", str(write_sweep(tmp_path, seeds=3)), "--db", str(db), "--workers", "1")
    assert result.exit_code == 0, result.output
    assert "1 new run; 2 already in the database" in result.stdout
    assert has_switches_column(db)
    with ResultsStore.open(db) as store:
        rows = store.rows()
        assert store.meta()["schema_version"] == "1"
    assert [r.switches is None for r in rows] == [True, True, False]
    doc = json.loads(invoke("report", str(db), "--json").stdout)
    assert doc["runs"] == 3 and doc["switches_unrecorded"] == 2
    assert doc["switches"] == build_report(rows[2:]).to_json()["switches"]
    assert all(e["recorded"] == 1 for e in doc["switches"])


@pytest.mark.slow
def test_reproduce_prints_the_synchrony_table(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    from swarmbt.experiments import reproduce as repro

    stand_in = repro.Experiment(
        name="sync",
        title="a switching stand-in",
        sweep_file="unused",
        table={"adaptive": {"near": repro.PaperNumbers(0.5, 50, 10)}},
    )
    sweep_file = write_sweep(tmp_path, seeds=2)
    monkeypatch.setitem(repro.EXPERIMENTS, "sync", stand_in)
    monkeypatch.setattr(repro, "sweep_path", lambda exp: sweep_file)
    db = tmp_path / "sync.sqlite"
    result = invoke("reproduce", "sync", "--runs", "2", "--db", str(db), "--workers", "1", "--json")
    assert result.exit_code == 0, result.stderr
    doc = json.loads(result.stdout)
    assert doc["report"]["switches"] and doc["report"]["switches_unrecorded"] == 0
    entry(doc["report"], "adaptive", "gradient", "sweeper", None)
    text = invoke("reproduce", "sync", "--runs", "2", "--db", str(db), "--workers", "1").stdout
    assert "adaptive: switch synchrony" in text and "gradient → sweeper" in text
    assert text.index("adaptive by food distance") < text.index("adaptive: switch synchrony") < text.index("ran on:")
