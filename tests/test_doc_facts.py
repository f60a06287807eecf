"""The figures the reference pages quote are the project's: every count of golden digests is the
number of entries in the file ``scripts/make_golden.py`` checks, every shipped default a page quotes
is the value the shipped scenarios and trees hold, and the sixteen reference pages stay short.

Each quoted default is a row of ``QUOTED``: the page, a pattern whose first group is the quoted
value, and where the truth lives. A page reworded so that a pattern no longer matches fails here:
update the row with the page."""

from __future__ import annotations

import json
import re
from collections.abc import Callable
from functools import cache
from pathlib import Path

import pytest
from typer.testing import CliRunner

from swarmbt.cli.app import app
from swarmbt.golden import read_entries
from swarmbt.scenario.loader import load_scenario
from swarmbt.scenario.model import Scenario as ScenarioModel
from tests.shipped import ROOT, SCENARIOS
from tests.test_doc_links import PAGES, _digest_counts

DOCS = ROOT / "docs"

# -- golden digests --------------------------------------------------------------------------------


def _golden_file() -> Path:
    """The file ``scripts/make_golden.py --check`` reads, as the script names it."""
    script = (ROOT / "scripts" / "make_golden.py").read_text(encoding="utf-8")
    match = re.search(r'^FILE = ROOT / "([^"]+)" / "([^"]+)" / "([^"]+)"', script, re.M)
    assert match, "scripts/make_golden.py no longer names its file as FILE = ROOT / ..."
    return ROOT.joinpath(*match.groups())


def test_every_quoted_count_of_golden_digests_is_the_number_of_entries_checked() -> None:
    held = len(read_entries(_golden_file()))
    assert held > 0
    # today no page quotes the count (they name the file instead); one that does must be right
    pages = [*PAGES, ROOT / "CHANGELOG.md", ROOT / "benchmarks" / "README.md"]
    quoted = [(page, n) for page in pages if page.is_file() and page.name != "history.md"
              for n in _digest_counts(page.read_text(encoding="utf-8"))]
    bad = [f"{page.relative_to(ROOT)}: {n}" for page, n in quoted if n != held]
    assert bad == [], f"{_golden_file().relative_to(ROOT)} holds {held} entries"


# -- shipped defaults ------------------------------------------------------------------------------


@cache
def _scenario(name: str) -> ScenarioModel:
    return load_scenario(SCENARIOS / f"{name}.yaml").model


@cache
def _tree_defaults() -> dict[str, dict[str, float]]:
    result = CliRunner().invoke(app, ["trees", "--json"])
    assert result.exit_code == 0, result.output
    return {tree["name"]: {name: float(p["default"]) for name, p in tree["params"].items()}
            for tree in json.loads(result.output)["trees"]}


def _tree(tree: str, param: str) -> Callable[[], float]:
    return lambda: _tree_defaults()[tree][param]


def _shipped(scenario: str, read: Callable[[ScenarioModel], float]) -> Callable[[], float]:
    return lambda: read(_scenario(scenario))


def _paper(read: Callable[[ScenarioModel], float]) -> Callable[[], float]:
    """A default of ``scenarios/include/paper.yaml``: the same in every paper scenario."""
    def value() -> float:
        values = {read(_scenario(name)) for name in ("gradient", "sweeper", "adaptive")}
        assert len(values) == 1, values
        return values.pop()
    return value


NUMBER = r"(\d+(?:[.,]\d+)*(?: \d{3})?)"

# (page, pattern whose group 1 is the quoted value, the value the project holds)
QUOTED: list[tuple[str, str, Callable[[], float]]] = [
    ("calibration.md", r"\| `swarm\.comm_range` \| " + NUMBER + " m", _paper(lambda m: m.swarm.comm_range)),
    ("calibration.md", r"\| `swarm\.robots` \| " + NUMBER, _paper(lambda m: m.swarm.robots)),
    ("calibration.md", r"\| `swarm\.body_radius` \| " + NUMBER, _paper(lambda m: m.swarm.body_radius)),
    ("calibration.md", r"\| `swarm\.max_speed` \| " + NUMBER, _paper(lambda m: m.swarm.max_speed)),
    ("calibration.md", r"\| `swarm\.pullers` \| " + NUMBER, _paper(lambda m: m.swarm.pullers)),
    ("calibration.md", r"\| `swarm\.start_spacing` \| " + NUMBER, _paper(lambda m: m.swarm.start_spacing)),
    ("calibration.md", r"\| `swarm\.substeps` \| " + NUMBER, _paper(lambda m: m.swarm.substeps)),
    ("calibration.md", r"\| `world\.arena_radius` \| " + NUMBER, _paper(lambda m: m.world.arena_radius)),
    ("calibration.md", r"\| `world\.nest\.radius` \| " + NUMBER, _paper(lambda m: m.world.nest.radius)),
    ("calibration.md", r"`max_hops: (\d+)`",
     _shipped("adaptive", lambda m: m.signals["walker_gradient"].gradient.max_hops)),  # type: ignore[union-attr]
    ("calibration.md", r"\| cap \| " + NUMBER + r" steps \| gradient", _shipped("gradient", lambda m: m.steps)),
    ("calibration.md", r"\| cap \| " + NUMBER + r" steps \| two sweeps", _shipped("adaptive", lambda m: m.steps)),
    ("calibration.md", r"\| `stop\.after_found` \| " + NUMBER + r" steps \(every shipped scenario\)",
     _paper(lambda m: m.stop.after_found)),  # type: ignore[arg-type, return-value]
    ("calibration-sweeper.md", r"radio range\s+r_c = " + NUMBER + " m", _paper(lambda m: m.swarm.comm_range)),
    ("calibration-sweeper.md", r"\| `a` \| " + NUMBER, _tree("sweep", "spring_a")),
    ("calibration-sweeper.md", r"\| `b` \| " + NUMBER, _tree("sweep", "spring_b")),
    ("calibration-sweeper.md", r"\| `c` \| " + NUMBER, _tree("sweep", "clock_c")),
    ("calibration-sweeper.md", r"\| `period_base`, `period_per_hop` \| " + NUMBER, _tree("sweep", "clock_period_base")),
    ("calibration-sweeper.md", r"\| `period_base`, `period_per_hop` \| \d+, " + NUMBER,
     _tree("sweep", "clock_period_per_hop")),
    ("calibration-sweeper.md", r"\| `gain` \| " + NUMBER, _tree("sweep", "move_gain")),
    ("calibration-sweeper.md", r"\| `nest_crowd` \| " + NUMBER, _tree("sweep", "nest_crowd")),
    ("calibration-sweeper.md", r"\| `nest_leave_chance` \| " + NUMBER, _tree("sweep", "nest_leave_chance")),
    ("calibration-sweeper.md", r"\| `stall_turns` \| " + NUMBER, _tree("sweep", "stall_turns")),
    ("experiments.md", r"\(sweeper " + NUMBER + " steps", _shipped("sweeper", lambda m: m.steps)),
    ("experiments.md", r"\(sweeper \d+ \d+ steps, adaptive " + NUMBER, _shipped("adaptive", lambda m: m.steps)),
    ("experiments.md", r"adaptive \d+ \d+, gradient " + NUMBER + r"\b", _shipped("gradient", lambda m: m.steps)),
    ("scenario-format.md", r"\| `comm_range` \| [^|]* \| `" + NUMBER + r"` \| radio range, metres \(the shipped",
     _paper(lambda m: m.swarm.comm_range)),
]


def _number(text: str) -> float:
    return float(text.replace(" ", "").replace(",", ""))


@pytest.mark.parametrize(("page", "pattern", "truth"), QUOTED, ids=[f"{p}:{r[:40]}" for p, r, _ in QUOTED])
def test_every_shipped_default_the_docs_quote_is_the_projects(
        page: str, pattern: str, truth: Callable[[], float]) -> None:
    text = (DOCS / page).read_text(encoding="utf-8")
    matches = re.findall(pattern, text)
    assert matches, f"docs/{page} no longer quotes /{pattern}/: update tests/test_doc_facts.py with the page"
    for quoted in matches:
        assert _number(quoted) == pytest.approx(truth()), f"docs/{page} quotes {quoted!r}; the project holds {truth()}"


def test_a_stale_default_is_caught() -> None:
    """The check can fail: a comm_range the shipped scenarios do not use."""
    pattern, truth = QUOTED[0][1], QUOTED[0][2]
    quoted = re.findall(pattern, "| `swarm.comm_range` | 1.0 m | ... |")
    assert quoted == ["1.0"] and _number(quoted[0]) != truth()


# -- the reference pages stay short ----------------------------------------------------------------

REFERENCE_PAGES = (
    "architecture", "behaviors", "calibration-sweeper", "calibration", "debugging", "decisions",
    "editor-setup", "errors", "experiments", "performance", "pictures", "python-api", "robustness",
    "scaling", "scenario-format", "trees",
)
"""The reference pages of issue 31 ("Docs as reference"); dated measurement history goes to
docs/history.md, and new pages are outside the count."""

TARGET_LINES = 3000
"""What the sixteen pages are to total."""

CEILING_LINES = 3000
"""What they may total: the target, reached. This ceiling only moves down (lower it whenever a
change shortens the pages; never raise it)."""


def _reference_lines() -> int:
    return sum(len((DOCS / f"{name}.md").read_text(encoding="utf-8").splitlines()) for name in REFERENCE_PAGES)


def test_the_reference_pages_do_not_grow() -> None:
    assert all((DOCS / f"{name}.md").is_file() for name in REFERENCE_PAGES)
    total = _reference_lines()
    assert total <= CEILING_LINES, (
        f"the reference pages total {total} lines (ceiling {CEILING_LINES}, target {TARGET_LINES}): move "
        "measurement history to docs/history.md and state each figure once")
