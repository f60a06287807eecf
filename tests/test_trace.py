"""``swarmbt trace`` and ``swarmbt.trace``: the records, their filter, and that tracing changes nothing."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest
from typer.testing import CliRunner

import swarmbt
from swarmbt.cli.app import app
from swarmbt.tracing.nodes import node_table
from swarmbt.tracing.when import Vocabulary, WhenError, parse_when

ROOT = Path(__file__).parent.parent
ADAPTIVE = ROOT / "scenarios" / "adaptive.yaml"
RECRUIT = ROOT / "scenarios" / "gallery" / "search_then_recruit.yaml"
NEAR_FOOD = {"world.food.distance": 0.4}  # found at step 7, every robot switches by step 8 (seed 0)
RECORD_KEYS = ["step", "robot", "phase", "role", "ticked", "blackboard", "heard", "tree"]


def invoke(*args: str) -> Any:
    return CliRunner().invoke(app, list(args), env={"COLUMNS": "200"})


def test_both_executors_give_the_same_records() -> None:
    kwargs: dict[str, Any] = {"robots": [0, 7, 19], "seed": 2, "steps": "1:12", "set": NEAR_FOOD}
    batched = swarmbt.trace(RECRUIT, executor="batched", **kwargs)
    oracle = swarmbt.trace(RECRUIT, executor="py_trees", **kwargs)
    assert len(batched.records) == 36
    assert batched.records == oracle.records
    assert {r["phase"] for r in batched.records} == {"search", "gradient"}  # both trees were traced


def test_tracing_changes_nothing_in_the_run() -> None:
    traced = swarmbt.trace(RECRUIT, robots=range(20), steps="5:30", set=NEAR_FOOD)
    plain = swarmbt.run(RECRUIT, steps=30, set=NEAR_FOOD)
    assert traced.result.state_digest == plain.runs[0].state_digest
    assert traced.result.to_json() == plain.runs[0].to_json()
    document = json.loads(invoke("run", str(RECRUIT), "--steps", "30", "--set", "world.food.distance=0.4",
                                 "--json").stdout)
    assert document["runs"][0]["state_digest"] == traced.result.state_digest


def test_the_json_document() -> None:
    result = invoke("trace", str(ADAPTIVE), "--robot", "3", "--robot", "18", "--seed", "1", "--steps", "4:6", "--json")
    assert result.exit_code == 0, result.output
    document = json.loads(result.stdout)
    assert document["scenario"] == "adaptive" and document["seed"] == 1
    records = document["records"]
    assert [(r["step"], r["robot"]) for r in records] == [(4, 3), (4, 18), (5, 3), (5, 18), (6, 3), (6, 18)]
    for record in records:
        assert list(record) == RECORD_KEYS
        assert record["phase"] == "gradient" and record["role"] in ("walker", "beacon")
        bb = record["blackboard"]
        assert {"role", "phase", "carrying", "nest_gradient", "walker_gradient", "give_up"} <= set(bb)
        assert record["role"] == ("walker", "beacon")[bb["role"]]
        assert bb["puller"] is (record["robot"] == 18)  # the last two robots pull the line
        for h in record["heard"]:
            assert set(h) == {"sender", "range", "bearing", "values"}
            assert 0 <= h["sender"] < 20 and h["sender"] != record["robot"]
            assert 0 < h["range"] <= 1.0 and -3.1416 < h["bearing"] <= 3.1416
            assert h["values"]["role"] in ("walker", "beacon")
        tree = record["tree"]
        root = tree[0]["path"]
        assert all(n["status"] in ("SUCCESS", "FAILURE", "RUNNING", "INVALID") for n in tree)
        assert all(n["path"] == root or n["path"].startswith(root + "/") for n in tree)
        assert all(n["path"].rsplit("/", 1)[-1].startswith(n["name"]) for n in tree)
        assert len({n["path"] for n in tree}) == len(tree)
        assert tree[0]["status"] != "INVALID"  # the root ticked
    # robot 3 starts in the cluster at the nest: it hears its neighbours from the first steps on
    assert records[0]["heard"]


def test_the_senders_heard_are_the_robots_in_range() -> None:
    record = swarmbt.trace(ADAPTIVE, robots=0, steps="1:1").records[0]
    everyone = swarmbt.trace(ADAPTIVE, robots=range(20), steps="1:1").records
    assert [h["sender"] for h in record["heard"]] == [h["sender"] for h in everyone[0]["heard"]]
    # what robot 0 heard from a sender is what that sender held at the start (its last broadcast)
    for h in record["heard"]:
        assert h["values"]["role"] == "walker"


def test_range_and_bearing_are_what_the_radio_gave_the_robot() -> None:
    """The recorded bearings are computed after the run; they must equal the radio's, bit for bit."""
    from swarmbt.sim import Simulation
    from swarmbt.tracing.record import TraceRecorder

    loaded = swarmbt.load(ADAPTIVE)
    sim = Simulation(loaded.model, loaded.trees, [3], steps=40)
    recorder = TraceRecorder([4, 11], first=1, last=40)
    recorder.attach(sim)
    seen: dict[tuple[int, int], dict[int, tuple[float, float]]] = {}

    def radio(s: Simulation) -> None:
        ctx = s.last_ctx
        assert ctx is not None
        for robot in (4, 11):
            heard = ctx.radio.to_dense("heard")[robot]
            seen[(s.step_count + 1, robot)] = {
                int(j): (float(ctx.radio.to_dense("range")[robot, j]), float(ctx.radio.to_dense("bearing")[robot, j]))
                for j in heard.nonzero()[0]
            }

    sim.observe_decisions(radio)
    sim.run()
    records = list(recorder.records())
    assert len(records) == 80 and any(r["heard"] for r in records)
    for r in records:
        assert {h["sender"]: (h["range"], h["bearing"]) for h in r["heard"]} == seen[(r["step"], r["robot"])]


def test_when_role_changed_keeps_the_steps_the_role_changed() -> None:
    every = swarmbt.trace(ADAPTIVE, robots=[2, 5], steps="1:120").records
    kept = swarmbt.trace(ADAPTIVE, robots=[2, 5], steps="1:120", when="role changed").records
    expected = []
    last = {2: "walker", 5: "walker"}
    for record in every:
        if record["role"] != last[record["robot"]]:
            expected.append((record["step"], record["robot"]))
        last[record["robot"]] = record["role"]
    assert expected, "a robot took a role in the first 120 steps"
    assert [(r["step"], r["robot"]) for r in kept] == expected


def test_when_phase_changed_and_node_status() -> None:
    switched = swarmbt.trace(RECRUIT, robots=[4], steps="1:20", set=NEAR_FOOD, when="phase changed").records
    assert len(switched) == 1
    record = switched[0]
    assert record["phase"] == "gradient" and record["ticked"] == "search"  # the tick that switched
    found = swarmbt.trace(RECRUIT, robots=range(20), steps="1:20", set=NEAR_FOOD,
                          when="node at_food is SUCCESS").records
    assert found and all(r["blackboard"]["phase"] == 1 or r["ticked"] == "search" for r in found)
    assert all(any(n["name"] == "at_food" and n["status"] == "SUCCESS" for n in r["tree"]) for r in found)
    quoted = swarmbt.trace(RECRUIT, robots=range(20), steps="1:20", set=NEAR_FOOD,
                           when="node 'touching the food: tell everyone' is SUCCESS and phase is gradient").records
    assert {r["robot"] for r in quoted} <= {r["robot"] for r in found}
    assert quoted


def test_the_text_shows_the_tree_with_py_trees_symbols() -> None:
    result = invoke("trace", str(RECRUIT), "--robot", "4", "--steps", "7:8", "--set", "world.food.distance=0.4")
    assert result.exit_code == 0, result.output
    out = result.stdout
    assert "step 7 · robot 4 · phase" in out and "step 8 · robot 4" in out
    assert "blackboard" in out and "heard (" in out
    assert "[o] selector [" in out and "--> random_walk [" in out
    assert "✓" in out or "✕" in out


@pytest.mark.parametrize(("args", "message"), [
    (["--when", "role chnged"], "--when: expected 'changed' or 'is' after 'role', got 'chnged' "
                                "(did you mean 'changed'?)"),
    (["--when", "node pick_up_fod is SUCCESS"], "(did you mean 'pick_up_food'?)"),
    (["--when", "node pick_up_food is DONE"], "'DONE' is not a status (one of SUCCESS, FAILURE, RUNNING, INVALID)"),
    (["--when", "role is bacon"], "'bacon' is not a role of this scenario (roles: walker, beacon)"),
    (["--when", "role changed phase changed"], "unexpected 'phase' after a complete condition"),
    (["--when", "node 'open"], "--when: cannot read"),
    (["--robot", "20"], "--robot: robot 20 does not exist: the scenario has 20 robots (0 to 19)"),
    (["--robot", "-1"], "--robot: must be at least 0, got -1"),
    (["--steps", "9:3"], "--steps: the last step (3) must be a whole number no earlier than the first (9)"),
    (["--steps", "x"], "--steps: 'x' is not a step window"),
])
def test_bad_input_is_one_error_line_and_exit_2(args: list[str], message: str) -> None:
    base = ["trace", str(ADAPTIVE), "--steps", "1:2"]
    if "--robot" not in args:
        base += ["--robot", "0"]
    result = invoke(*base, *args)
    assert result.exit_code == 2, result.output
    assert message in result.stderr
    assert result.stderr.count("error:") == 1 and "Traceback" not in result.stderr


def test_the_when_grammar() -> None:
    words = Vocabulary(keys=["role", "phase", "carrying", "delivered"], roles=["walker", "beacon"],
                       phases=["search"], nodes=["at_food", "a/b"])
    record = {"role": "beacon", "phase": "search", "blackboard": {"role": 1, "carrying": True, "delivered": 2},
              "tree": [{"name": "at_food", "path": "a/b", "status": "FAILURE"}]}
    before = {"role": 0, "carrying": True, "delivered": 2}

    def holds(text: str) -> bool:
        return parse_when(text, words)(record, before)

    assert holds("role changed") and not holds("carrying changed")
    assert holds("carrying is true") and holds("delivered is 2") and not holds("delivered is 3")
    assert holds("node at_food is failure") and holds("node a/b is FAILURE") and not holds("node at_food is SUCCESS")
    assert holds("not carrying changed and role is beacon")
    assert holds("carrying changed or role changed") and not holds("carrying changed or not role changed")
    assert holds("carrying changed and role changed or role is beacon")  # and binds tighter than or
    for bad in ("", "role", "node", "node at_food", "nest_gradient changed", "carrying is maybe"):
        with pytest.raises(WhenError):
            parse_when(bad, words)


def test_node_paths_tell_apart_siblings_that_share_a_name() -> None:
    loaded = swarmbt.load(ADAPTIVE)
    rows = node_table(loaded.trees["gradient"])
    paths = [r.path for r in rows]
    assert len(set(paths)) == len(paths)
    assert paths[1] == "selector/sequence[0]" and rows[1].name == "sequence"
    assert [r.depth for r in rows[:3]] == [0, 1, 2]
