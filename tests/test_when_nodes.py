"""``--when`` names a node by its name, its path, its type alone, or its type with some parameters."""

from __future__ import annotations

import pytest

from swarmbt.tracing.when import Vocabulary, WhenError, node_matches, parse_when

NODES = ["selector", "emit_flood(signal=found)", "hears_role(role=beacon, at_least=5)", "carry food home",
         "selector/carry food home/drop_food", "drop_food"]
WORDS = Vocabulary(keys=["role"], roles=["walker", "beacon"], phases=["search"], nodes=NODES)


@pytest.mark.parametrize(("pattern", "name", "expected"), [
    ("emit_flood(signal=found)", "emit_flood(signal=found)", True),
    ("emit_flood", "emit_flood(signal=found)", True),
    ("emit_flood(signal=found)", "emit_flood(signal=lost)", False),
    ("hears_role(role=beacon)", "hears_role(role=beacon, at_least=5)", True),
    ("hears_role(at_least=5)", "hears_role(role=beacon, at_least=5)", True),
    ("hears_role(role=walker)", "hears_role(role=beacon, at_least=5)", False),
    ("hears_role(role=beacon, at_most=2)", "hears_role(role=beacon, at_least=5)", False),
    ("carry food home", "carry food home", True),
    ("carry", "carry food home", False),
    ("emit", "emit_flood(signal=found)", False),
])
def test_node_patterns(pattern: str, name: str, expected: bool) -> None:
    assert node_matches(pattern, name, f"selector/{name}") is expected


def _record(name: str, status: str) -> dict[str, object]:
    return {"blackboard": {"role": 0}, "tree": [{"name": name, "path": f"selector/{name}", "status": status}]}


def test_a_bare_type_keeps_records_of_any_node_of_that_type() -> None:
    test = parse_when("node emit_flood is SUCCESS", WORDS)
    assert test(_record("emit_flood(signal=found)", "SUCCESS"), {})
    assert not test(_record("emit_flood(signal=found)", "FAILURE"), {})
    assert not test(_record("drop_food", "SUCCESS"), {})


def test_an_unknown_node_suggests_from_the_scenarios_own_nodes() -> None:
    with pytest.raises(WhenError) as err:
        parse_when("node emit_flod is SUCCESS", WORDS)
    assert "emit_flood" in str(err.value)
