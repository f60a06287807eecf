"""Every node of the library is registered, documented, well-formed, and has its own test file."""

from __future__ import annotations

import importlib
import json
from pathlib import Path

import pytest

from swarmbt.bt.node import REGISTRY, Node
from swarmbt.testing import check_node_class

HERE = Path(__file__).parent
DOCS = HERE.parent.parent / "docs" / "behaviors.md"

LIBRARY = [cls for cls in REGISTRY.classes() if cls.__module__.startswith("swarmbt.behaviors.")]

# names the shipped scenarios and trees rely on
CONTRACT = {
    "role_is", "hears_role", "carrying_food", "at_nest", "at_food", "obstacle_ahead", "is_puller",
    "signal_nonzero", "signal_zero_for", "hears_signal", "chance", "phase_is", "clock_turns_at_least",
    "set_role", "hold_position", "random_walk", "follow_gradient", "pick_up_food", "drop_food",
    "spring_force", "clock_force", "move_along_force", "emit_flood", "reset_clock",
}


def ids(cls: type[Node]) -> str:
    return cls.name


def test_contract_names_are_registered() -> None:
    assert {cls.name for cls in LIBRARY} >= CONTRACT


def test_library_installs_under_the_swarmbt_namespace() -> None:
    package = importlib.import_module("swarmbt.behaviors")
    assert package.__name__ == "swarmbt.behaviors"
    assert len(LIBRARY) >= len(CONTRACT)  # registered from swarmbt.behaviors.*, not a top-level copy


@pytest.mark.parametrize("cls", LIBRARY, ids=ids)
def test_node_has_its_test_file(cls: type[Node]) -> None:
    assert (HERE / f"test_{cls.name}.py").is_file(), f"tests/behaviors/test_{cls.name}.py is missing"


@pytest.mark.parametrize("cls", LIBRARY, ids=ids)
def test_node_is_well_formed(cls: type[Node]) -> None:
    assert check_node_class(cls) == []


@pytest.mark.parametrize("cls", LIBRARY, ids=ids)
def test_node_describes_itself(cls: type[Node]) -> None:
    d = cls.describe()
    assert d["name"] == cls.name
    assert d["kind"] in ("condition", "action")
    assert len(d["doc"]) > 20
    for p in d["params"]:
        assert p["description"].strip(), f"{cls.name}.{p['name']} has no description"
        assert p["type"] != "any"
    assert d["primary"] is None or d["primary"] in {p["name"] for p in d["params"]}
    json.dumps(d)  # `swarmbt behaviors --json` can print it


@pytest.mark.parametrize("cls", LIBRARY, ids=ids)
def test_node_is_documented_in_docs(cls: type[Node]) -> None:
    text = DOCS.read_text(encoding="utf-8")
    heading = f"### `{cls.name}`\n"
    assert heading in text, f"docs/behaviors.md has no section for {cls.name}"
    section = text.split(heading, 1)[1].split("\n### ", 1)[0].split("\n## ", 1)[0]
    for name in cls.Params.model_fields:
        assert f"| `{name}` |" in section, f"{cls.name}.{name} is not in its docs table"


def test_every_node_test_file_names_a_node() -> None:
    names = {cls.name for cls in LIBRARY}
    stray = [
        p.name
        for p in HERE.glob("test_*.py")
        if p.name != "test_registry_coverage.py" and p.stem.removeprefix("test_") not in names
    ]
    assert stray == []
