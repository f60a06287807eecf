"""The ablation table: variant names parsed by the sweep's scheme, each addition's paired effect
computed world by world against its base, and `swarmbt report` printing it, its JSON and its figure."""

from __future__ import annotations

import json
from dataclasses import replace
from pathlib import Path

import pytest

from swarmbt.experiments.ablation import Variant, ablation_rows, paired_effect, variant_of
from swarmbt.experiments.report import build_report
from swarmbt.experiments.store import RunRow

from .conftest import invoke
from .rows import database_of, run_row

DISTANCE = "world.food.distance"


def runs(scenario: str, found_by_seed: dict[int, bool], distance: float = 1.0) -> list[RunRow]:
    return [
        run_row(scenario=scenario, scenario_file=f"{scenario}.yaml",
                scenario_hash=f"{scenario}-{distance}".ljust(64, "0"), grid={DISTANCE: distance},
                food_distance=distance, seed=seed, found=found,
                time_found=100 + seed if found else None, found_in_phase=scenario if found else None)
        for seed, found in found_by_seed.items()
    ]


def test_names_follow_the_sweeps_scheme() -> None:
    assert variant_of("adaptive") == Variant("adaptive", "shipped")
    assert variant_of("literal-sweeper") == Variant("sweeper", "literal")
    assert variant_of("gradient-switches-off") == Variant("gradient", "switches-off")
    assert variant_of("adaptive-minus-nest_gradient_guard") == Variant("adaptive", "minus", "nest_gradient_guard")
    assert variant_of("literal-adaptive-plus-sweeping_flood") == Variant("adaptive", "plus", "sweeping_flood")
    assert variant_of("literal-adaptive-plus-sweeping_flood").base == "literal-adaptive"  # type: ignore[union-attr]
    assert variant_of("adaptive-minus-x").base == "adaptive"  # type: ignore[union-attr]
    for other in ("random_walk", "literal-adaptive-minus-x", "adaptive-plus-x", "literal-gradient-switches-off",
                  "gradient-extra"):
        assert variant_of(other) is None, other


def test_the_effect_is_paired_world_by_world() -> None:
    base = runs("adaptive", {0: True, 1: True, 2: False, 3: True})
    # seed 4 has no partner and is left out; of the 4 shared worlds one is lost and one gained
    variant = runs("adaptive-minus-x", {0: True, 1: False, 2: True, 3: False, 4: False})
    effect = paired_effect(variant, base)
    assert effect is not None and effect.worlds == 4
    assert effect.mean == pytest.approx(-0.25)  # differences 0, -1, +1, -1
    assert effect.low < effect.mean < effect.high
    # time: over the worlds both found it in (seeds 0 and 3 here: seed 3's variant did not), 0 steps
    assert effect.time_worlds == 1 and effect.time_mean == 0.0
    sooner = paired_effect([replace(r, time_found=50) for r in base if r.found], base)
    assert sooner is not None and sooner.time_worlds == 3 and sooner.time_mean == pytest.approx(-50 - 4 / 3)
    # the same worlds at another distance are other worlds
    assert paired_effect(runs("adaptive-minus-x", {0: True}, distance=2.0), base) is None


def test_the_table_orders_the_rows_and_compares_each_with_its_base() -> None:
    rows = (runs("adaptive", dict.fromkeys(range(10), True))
            + runs("adaptive-minus-x", {s: s < 5 for s in range(10)})
            + runs("literal-adaptive", dict.fromkeys(range(10), False))
            + runs("literal-adaptive-plus-x", {s: s < 3 for s in range(10)})
            + runs("adaptive-switches-off", {s: s < 8 for s in range(10)})
            + runs("gradient", {s: s < 2 for s in range(10)}))
    table = ablation_rows(build_report(rows), rows)
    assert [r.scenario for r in table] == ["gradient", "literal-adaptive", "adaptive-switches-off", "adaptive",
                                           "adaptive-minus-x", "literal-adaptive-plus-x"]
    effects = {r.scenario: r.effect.mean if r.effect is not None else None for r in table}
    assert effects["adaptive-minus-x"] == pytest.approx(-0.5)
    assert effects["literal-adaptive-plus-x"] == pytest.approx(0.3)
    assert effects["adaptive-switches-off"] == pytest.approx(-0.2)
    assert effects["adaptive"] is None and effects["literal-adaptive"] is None
    # a plain reproduction (no variant beside a base) has no ablation table
    plain = runs("adaptive", {0: True}) + runs("gradient", {0: False})
    assert ablation_rows(build_report(plain), plain) == ()


def test_report_prints_the_table_its_json_and_the_figure(tmp_path: Path) -> None:
    pytest.importorskip("matplotlib")
    rows = (runs("sweeper", dict.fromkeys(range(6), True))
            + runs("sweeper-minus-relative_springs", {s: s < 1 for s in range(6)}))
    db = database_of(tmp_path / "ablation.sqlite", rows)
    done = invoke("report", str(db), "--json", "--plots", str(tmp_path / "img"))
    assert done.exit_code == 0, done.output
    doc = json.loads(done.stdout)
    by_name = {r["scenario"]: r for r in doc["ablation"]}
    assert by_name["sweeper-minus-relative_springs"]["effect"]["mean"] == pytest.approx(-5 / 6, abs=1e-4)
    assert by_name["sweeper-minus-relative_springs"]["base"] == "sweeper"
    assert (tmp_path / "img" / "ablation.png").stat().st_size > 1000
    shown = invoke("report", str(db))
    assert shown.exit_code == 0 and "ablation: every variant" in shown.output and "relative_spr" in shown.output
