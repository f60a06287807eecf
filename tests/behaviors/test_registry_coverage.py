"""Every node of the library is registered, documented, well-formed, and has its own test file."""

from __future__ import annotations

import importlib
import json
import math
import re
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


PARAMETER = re.compile(r"`(\w+)` \(([^()]*)\)")
REQUIRED = object()
"""What ``required`` in a parameter line stands for: no default."""


def documented_parameters(section: str) -> dict[str, str] | None:
    """``name -> what its parentheses say`` from a node section's parameter line
    ("Parameters: `role` (required, primary) · `at_least` (0)", to the end of its paragraph), or
    None when the section has none."""
    if "Parameters: " not in section:
        return None
    line = " ".join(section.split("Parameters: ", 1)[1].split("\n\n", 1)[0].split())
    return dict(PARAMETER.findall(line))


def shown_default(text: str) -> object:
    """The value a parameter line's default stands for: ``required``, ``none``, ``true``, ``π/8``,
    a number or a `name`."""
    text = text.split(":", 1)[0].strip()
    words: dict[str, object] = {"required": REQUIRED, "none": None, "true": True, "false": False}
    if text in words:
        return words[text]
    if text.startswith("π"):
        return math.pi / float(text.removeprefix("π").removeprefix("/") or 1)
    if text.startswith("`") and text.endswith("`"):
        return text.strip("`")
    return float(text)


def section_of(cls: type[Node]) -> str:
    text = DOCS.read_text(encoding="utf-8")
    heading = f"### `{cls.name}`\n"
    assert heading in text, f"docs/behaviors.md has no section for {cls.name}"
    return text.split(heading, 1)[1].split("\n### ", 1)[0].split("\n## ", 1)[0]


@pytest.mark.parametrize("cls", LIBRARY, ids=ids)
def test_node_is_documented_in_docs(cls: type[Node]) -> None:
    """Every parameter of every node is named in its section's parameter line, with the code's
    default, and marked primary exactly when it is; the line names no parameter the node lacks."""
    described = cls.describe()
    documented = documented_parameters(section_of(cls))
    if not described["params"]:
        assert documented is None, f"{cls.name} has no parameters, yet its section lists some"
        return
    assert documented is not None, f"docs/behaviors.md: {cls.name}'s section has no 'Parameters: ' line"
    assert list(documented) == [p["name"] for p in described["params"]], (
        f"{cls.name}: its parameter line names {list(documented)}")
    for p in described["params"]:
        said, code = documented[p["name"]], p["default"]
        default = shown_default(said.removesuffix(", primary"))
        assert said.endswith(", primary") == (p["name"] == described["primary"]), f"{cls.name}.{p['name']}: primary?"
        if p["required"]:
            assert default is REQUIRED, f"{cls.name}.{p['name']} is required; the docs say ({said})"
        elif isinstance(default, float) and not isinstance(code, bool):
            assert default == pytest.approx(code), f"{cls.name}.{p['name']}: ({said}), the code {code!r}"
        else:
            assert default == code, f"{cls.name}.{p['name']}: ({said}), the code {code!r}"


def test_a_stale_parameter_line_is_caught() -> None:
    """The check above can fail: a line missing a parameter, or quoting another default."""
    documented = documented_parameters("Text.\nParameters: `role` (required, primary) · `at_least` (2)\n\nMore.")
    assert documented == {"role": "required, primary", "at_least": "2"}
    assert shown_default(documented["at_least"]) != 0
    assert shown_default("none: no bound") is None
    assert shown_default("π/8") == pytest.approx(math.pi / 8)
    assert shown_default("`nest_gradient`") == "nest_gradient"
    assert documented_parameters("No parameters here.") is None


def test_every_node_test_file_names_a_node() -> None:
    names = {cls.name for cls in LIBRARY}
    stray = [
        p.name
        for p in HERE.glob("test_*.py")
        if p.name != "test_registry_coverage.py" and p.stem.removeprefix("test_") not in names
    ]
    assert stray == []
