"""The README and docs show what the code does: the quickstart commands, the adaptive scenario."""

from __future__ import annotations

import re
import shutil
from pathlib import Path

from swarmbt.scenario.loader import load_scenario
from tests.shipped import ROOT


def _fenced(text: str) -> list[str]:
    return re.findall(r"```[\w-]*\n(.*?)```", text, re.S)


def test_readme_quickstart_is_two_commands_and_ci_runs_the_test_one() -> None:
    readme = (ROOT / "README.md").read_text()
    quick = readme.split("## Quickstart", 1)[1].split("\n## ", 1)[0]
    commands = [line for block in _fenced(quick) for line in block.splitlines() if line.strip()]
    assert len(commands) == 2
    run, test = commands
    assert "pip install" in run and "swarmbt run scenarios/" in run
    assert "pip install" in test and "python -m pytest" in test
    assert test in (ROOT / ".ci" / "run").read_text()
    scenario = run.rsplit("swarmbt run ", 1)[1].split()[0]
    assert (ROOT / scenario).is_file()


def test_readme_shows_the_adaptive_scenario_as_shipped() -> None:
    readme = (ROOT / "README.md").read_text()
    shipped = (ROOT / "scenarios" / "adaptive.yaml").read_text()
    assert shipped in [block for block in _fenced(readme)]


def test_every_docs_page_the_readme_links_exists() -> None:
    readme = (ROOT / "README.md").read_text()
    for link in re.findall(r"\]\(((?:docs|scenarios|swarmbt)/[^)#]+)\)", readme):
        assert (ROOT / link).exists(), link



def test_the_scenario_format_pages_full_example_loads(tmp_path: Path) -> None:
    # the page opens with a whole scenario that extends include/paper.yaml: load it beside a copy
    page = (ROOT / "docs" / "scenario-format.md").read_text()
    example = re.findall(r"```yaml\n(.*?)```", page, re.S)[0]
    assert example.startswith("name: adaptive")
    (tmp_path / "include").mkdir()
    shutil.copy(ROOT / "scenarios" / "include" / "paper.yaml", tmp_path / "include" / "paper.yaml")
    (tmp_path / "example.yaml").write_text(example)
    scenario = load_scenario(tmp_path / "example.yaml")
    assert scenario.model.phases.initial == "gradient"
