"""swarmbt.testing: the node harness, its contract checks, and the rows-independence check."""

from __future__ import annotations

import re
import sys
import types
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from pydantic import Field

from swarmbt.bt import status as st
from swarmbt.bt.context import IndexArray, TickContext
from swarmbt.bt.node import Node, NodeParams, WorldInfo
from swarmbt.bt.runner import ExecutorKind
from swarmbt.bt.spec import parse_tree
from swarmbt.errors import ScenarioError
from swarmbt.testing import (
    HarnessError,
    NodeHarness,
    TreeHarness,
    assert_rows_independent,
    check_node_class,
    make_node,
    node_params,
)

DOCS = Path(__file__).resolve().parent.parent / "docs" / "behaviors.md"


# -- small test doubles (not registered) -----------------------------------------------------------


class Recorder(Node):
    """Records its lifecycle calls; RUNNING for even rows, SUCCESS for odd ones."""

    name = "recorder"

    class Params(NodeParams):
        pass

    def __init__(self, params: NodeParams | None = None, *, stream: int = 0, path: str = "") -> None:
        super().__init__(params, stream=stream, path=path)
        self.calls: list[tuple[str, list[int], int | None]] = []

    def initialise(self, ctx: TickContext, idx: IndexArray) -> None:
        self.calls.append(("initialise", idx.tolist(), None))

    def update(self, ctx: TickContext, idx: IndexArray) -> np.ndarray:
        self.calls.append(("update", idx.tolist(), None))
        return np.where(idx % 2 == 0, st.RUNNING, st.SUCCESS).astype(np.int8)

    def terminate(self, ctx: TickContext, idx: IndexArray, new_status: int) -> None:
        self.calls.append(("terminate", idx.tolist(), new_status))


class BatchMean(Node):
    """Wrong on purpose: SUCCESS when the robot's delivered count is above the mean of the rows ticked."""

    name = "batch_mean"

    class Params(NodeParams):
        pass

    def update(self, ctx: TickContext, idx: IndexArray) -> np.ndarray:
        d = ctx.bb["delivered"][idx]
        return st.from_bool(d >= d.mean())


class CallCounter(Node):
    """Wrong on purpose: keeps per-call state in a Python attribute instead of a blackboard key."""

    name = "call_counter"

    class Params(NodeParams):
        pass

    calls = 0

    def update(self, ctx: TickContext, idx: IndexArray) -> np.ndarray:
        self.calls += 1
        return np.full(len(idx), st.SUCCESS if self.calls % 2 else st.FAILURE, dtype=np.int8)


class PeekNeighbour(Node):
    """Wrong on purpose: reads robot i-1's blackboard directly instead of hearing its message."""

    name = "peek_neighbour"

    class Params(NodeParams):
        pass

    def update(self, ctx: TickContext, idx: IndexArray) -> np.ndarray:
        left = np.maximum(idx - 1, 0)
        ctx.bb["delivered"][idx] = ctx.bb["delivered"][left] + 1
        return np.full(len(idx), st.SUCCESS, dtype=np.int8)


class WritesEveryone(Node):
    """Wrong on purpose: writes rows it was not ticked for."""

    name = "writes_everyone"

    class Params(NodeParams):
        pass

    def update(self, ctx: TickContext, idx: IndexArray) -> np.ndarray:
        ctx.bb["carrying"][:] = True
        return np.full(len(idx), st.SUCCESS, dtype=np.int8)


class BadStatus(Node):
    """Wrong on purpose: returns what its parameter says."""

    name = "bad_status"

    class Params(NodeParams):
        kind_of_wrong: str = Field(default="dtype", description="dtype, shape or code")

    params: Params

    def update(self, ctx: TickContext, idx: IndexArray) -> np.ndarray:
        if self.params.kind_of_wrong == "dtype":
            return np.ones(len(idx), dtype=np.int64)
        if self.params.kind_of_wrong == "shape":
            return np.ones(len(idx) + 1, dtype=np.int8)
        return np.zeros(len(idx), dtype=np.int8)


class CopyRoleOfRobotZero(Node):
    """Right: takes the role robot 0 broadcast (heard or not, it is in the message table)."""

    name = "copy_role_of_robot_zero"

    class Params(NodeParams):
        pass

    def update(self, ctx: TickContext, idx: IndexArray) -> np.ndarray:
        sent = ctx.radio.messages["role"][ctx.world_of[idx], 0]
        ctx.bb["role"][idx] = 1 - sent
        return np.full(len(idx), st.SUCCESS, dtype=np.int8)


# -- building the situation -------------------------------------------------------------------------


def test_place_computes_range_bearing_and_relative_position_in_own_frame() -> None:
    h = NodeHarness("at_nest", robots=3)
    h.place([(0.0, 0.0, np.pi / 2), (0.6, 0.0, 0.0), (0.0, 2.0, 0.0)])
    assert h.heard[0].tolist() == [False, True, False]  # never itself; robot 2 is out of range
    assert h.range[0, 1] == pytest.approx(0.6)
    assert h.bearing[0, 1] == pytest.approx(-np.pi / 2)  # facing north, east is to the right
    assert (h.rel_x[0, 1], h.rel_y[0, 1]) == pytest.approx((0.0, -0.6), abs=1e-12)
    assert h.bearing[1, 0] == pytest.approx(np.pi)  # robot 1 faces east: robot 0 is behind it


def test_poses_without_headings_face_east() -> None:
    h = NodeHarness("at_nest", robots=2)
    h.place([(0.0, 0.0), (0.0, 0.5)])
    assert h.bearing[0, 1] == pytest.approx(np.pi / 2)


def test_robots_hear_nothing_until_placed_or_linked() -> None:
    h = NodeHarness("at_nest", robots=3)
    assert not h.heard.any()
    h.link(0, 2, range=0.4, bearing=1.0)
    assert h.heard.tolist() == [[False, False, True], [False] * 3, [False] * 3]
    assert (h.rel_x[0, 2], h.rel_y[0, 2]) == pytest.approx((0.4 * np.cos(1.0), 0.4 * np.sin(1.0)))
    h.unlink(0, 2)
    assert not h.heard.any()
    with pytest.raises(ValueError):
        h.link(1, 1, range=0.1, bearing=0.0)


def test_worlds_are_separate() -> None:
    signals = {"food_gradient": "gradient"}
    h = NodeHarness("hears_signal", "food_gradient", robots=2, worlds=2, signals=signals)
    h.place([(0, 0, 0), (0.3, 0, 0)] * 2)
    assert h.heard.shape == (4, 2)  # one column per robot of the receiver's own world
    h.broadcast("food_gradient", [[0, 3], [0, 0]])  # per world × robot
    assert h.tick().tolist() == [st.SUCCESS, st.FAILURE, st.FAILURE, st.FAILURE]


def test_place_one_world_leaves_the_others() -> None:
    h = NodeHarness("at_nest", robots=2, worlds=2)
    h.place([(0, 0, 0), (0.3, 0, 0)], world=1)
    assert not h.heard[:2].any()
    assert h.heard[2:].tolist() == [[False, True], [True, False]]


def test_pullers_get_a_compass_that_follows_their_heading() -> None:
    h = NodeHarness("is_puller", robots=3, pullers=2)
    h.place([(0, 0, 0.5), (0.2, 0, -1.0), (0.4, 0, 2.0)])
    assert np.isnan(h.senses.compass[0])
    assert h.senses.compass[1:].tolist() == [-1.0, 2.0]
    assert h.bb["puller"].tolist() == [False, True, True]  # the last robots, as in a run


def test_the_harness_puts_pullers_where_a_run_does() -> None:
    from swarmbt.scenario.loader import load_scenario
    from swarmbt.sim import Simulation

    loaded = load_scenario("scenarios/sweeper.yaml", ["swarm.robots=7", "swarm.pullers=3"])
    sim = Simulation(loaded.model, loaded.trees, [0, 1])
    h = NodeHarness("is_puller", robots=7, worlds=2, pullers=3)
    assert h.bb["puller"].tolist() == sim.bb["puller"].tolist()


def test_blackboard_has_builtin_signal_and_node_keys() -> None:
    h = NodeHarness("random_walk", robots=2, signals={"nest_gradient": "gradient", "give_up": "flood"})
    for key in ("role", "puller", "phase", "phase_since", "carrying", "delivered", "cmd_x", "cmd_y",
                "force_x", "force_y", "nest_gradient", "nest_gradient.zero_for",
                "nest_gradient.nonzero_for", "give_up", "random_walk.turn"):
        assert key in h.bb
    assert h.bb["give_up"].dtype == np.bool_
    assert set(h.messages()) == {"role", "puller", "nest_gradient", "give_up"}


def test_initial_role_comes_from_the_hardware() -> None:
    h = NodeHarness("role_is", "beacon", robots=2, hardware={"initial_role": "beacon"})
    assert h.tick().tolist() == [st.SUCCESS, st.SUCCESS]


def test_set_checks_lengths() -> None:
    h = NodeHarness("at_nest", robots=3)
    with pytest.raises(ValueError):
        h.set("carrying", [True, False])
    h.set("carrying", [True, False], rows=[0, 2])
    assert h.bb["carrying"].tolist() == [True, False, False]


def test_broadcast_overrides_and_none_restores() -> None:
    h = NodeHarness("at_nest", robots=2)
    h.set("role", [1, 0])
    h.broadcast("role", [0, 0])
    assert h.messages()["role"].tolist() == [[0, 0]]
    h.broadcast("role", None)
    assert h.messages()["role"].tolist() == [[1, 0]]


def test_motion_keys_are_cleared_each_step_unless_set_for_it() -> None:
    h = NodeHarness("at_nest", robots=1)
    h.set("cmd_x", 0.02)
    h.tick()
    assert h.bb["cmd_x"][0] == 0.02  # set for this step: kept
    h.tick()
    assert h.bb["cmd_x"][0] == 0.0  # a new step starts with no command


def test_step_advances_per_tick() -> None:
    h = NodeHarness("at_nest", step=10)
    h.tick()
    h.tick_each()
    assert h.step == 12


# -- parameters: the same errors as a tree file ------------------------------------------------------


@pytest.mark.parametrize(
    ("name", "raw"),
    [
        ("follow_gradient", {"signl": "food_gradient"}),
        ("follow_gradient", {"signal": "food_gradeint"}),
        ("follow_gradient", {"signal": "food_gradient", "speed": 2.0}),
        ("chance", "0.5"),
        ("hold_position", 3),
        ("hears_role", {"role": "beacon", "at_least": 4, "at_most": 2}),
    ],
)
def test_parameter_errors_are_the_tree_loaders(name: str, raw: Any) -> None:
    world = WorldInfo(signals={"food_gradient": "gradient"}, roles=("walker", "beacon"), robots=1, pullers=0)
    with pytest.raises(ScenarioError) as from_yaml:
        parse_tree({name: raw}, (), resolve=lambda n, p: (None, p), world=world)
    with pytest.raises(ScenarioError) as from_harness:
        NodeHarness(name, raw, signals={"food_gradient": "gradient"})
    assert str(from_harness.value) == str(from_yaml.value)
    assert from_harness.value.path == from_yaml.value.path


def test_unregistered_classes_are_validated_too() -> None:
    world = WorldInfo(signals={}, roles=("walker", "beacon"), robots=1, pullers=0)
    params = node_params(BadStatus, {"kind_of_wrong": "shape"}, world=world)
    assert params == BadStatus.Params(kind_of_wrong="shape")
    with pytest.raises(ScenarioError) as err:
        node_params(BadStatus, {"kind_of_wong": "shape"}, world=world)
    assert err.value.hint == "kind_of_wrong"
    node = make_node(BadStatus, None, world=world, stream=3, path="0.1")
    assert (node.stream, node.path) == (3, "0.1")


# -- ticking like an executor ------------------------------------------------------------------------


def test_lifecycle_follows_the_executors() -> None:
    h = NodeHarness(Recorder, robots=3)
    node = h.node
    assert isinstance(node, Recorder)
    assert h.tick().tolist() == [st.RUNNING, st.SUCCESS, st.RUNNING]
    assert node.calls == [("initialise", [0, 1, 2], None), ("update", [0, 1, 2], None),
                          ("terminate", [1], int(st.SUCCESS))]
    node.calls.clear()
    h.tick()
    assert node.calls[0] == ("initialise", [1], None)  # rows 0 and 2 were RUNNING: no initialise
    node.calls.clear()
    h.interrupt(rows=[0, 1])
    assert node.calls == [("terminate", [0], int(st.INVALID))]
    node.calls.clear()
    h.tick(rows=[0])
    assert node.calls[0] == ("initialise", [0], None)


def test_tick_each_ticks_one_row_at_a_time_in_either_order() -> None:
    h = NodeHarness(Recorder, robots=3)
    node = h.node
    assert isinstance(node, Recorder)
    assert h.tick_each(reverse=True).tolist() == [st.RUNNING, st.SUCCESS, st.RUNNING]
    updates = [idx for what, idx, _ in node.calls if what == "update"]
    assert updates == [[2], [1], [0]]


def test_all_rows_hear_the_messages_of_the_start_of_the_step() -> None:
    h = NodeHarness(CopyRoleOfRobotZero, robots=3)
    assert h.tick_each().tolist() == [st.SUCCESS] * 3
    assert h.bb["role"].tolist() == [1, 1, 1]  # robot 0 became a beacon, but the others heard "walker"
    assert_rows_independent(h)


@pytest.mark.parametrize("wrong", ["dtype", "shape", "code"])
def test_bad_statuses_are_reported(wrong: str) -> None:
    h = NodeHarness(BadStatus, {"kind_of_wrong": wrong}, robots=2)
    with pytest.raises(HarnessError, match="bad_status"):
        h.tick()


def test_writing_other_robots_rows_is_reported() -> None:
    h = NodeHarness(WritesEveryone, robots=3)
    with pytest.raises(HarnessError, match=r"wrote 'carrying' of rows \[0, 2\]"):
        h.tick(rows=[1])
    assert NodeHarness(WritesEveryone, robots=3).tick().tolist() == [st.SUCCESS] * 3


# -- the rows-independence check catches what it is for ----------------------------------------------


def test_catches_results_that_depend_on_the_batch() -> None:
    h = NodeHarness(BatchMean, robots=3)
    h.set("delivered", [1, 2, 3])
    with pytest.raises(AssertionError, match="statuses differ"):
        assert_rows_independent(h)


def test_catches_python_attribute_state() -> None:
    with pytest.raises(AssertionError, match="statuses differ"):
        assert_rows_independent(NodeHarness(CallCounter, robots=2))


def test_catches_reading_other_robots_blackboards() -> None:
    with pytest.raises(AssertionError, match="key 'delivered' differs"):
        assert_rows_independent(NodeHarness(PeekNeighbour, robots=3))


def test_leaves_the_harness_untouched_and_returns_statuses() -> None:
    h = NodeHarness("chance", 0.5, robots=4, step=3)
    history = assert_rows_independent(h, steps=2)
    assert h.step == 3
    assert len(history) == 2
    assert history[0].tolist() == h.tick().tolist()


# -- whole trees through the real executors ----------------------------------------------------------

BEACON_TREE = {
    "sequence": [
        {"role_is": "beacon"},
        {"selector": [{"subtree": "leave_crowd"}, "hold_position"]},
    ]
}
SUBTREES = {
    "leave_crowd": {"sequence": [{"hears_role": {"role": "beacon", "at_least": 5}}, {"chance": 0.5},
                                 {"set_role": "walker"}]},
}


def crowded_beacons(executor: ExecutorKind) -> TreeHarness:
    h = TreeHarness(BEACON_TREE, subtrees=SUBTREES, executor=executor, robots=7, worlds=2)
    ring = [(0.0, 0.0, 0.0)] + [(0.3 * np.cos(a), 0.3 * np.sin(a), a) for a in np.arange(6) * np.pi / 3]
    h.place(ring * 2)
    h.set("role", 1)
    return h


@pytest.mark.parametrize("executor", ["batched", "py_trees"])
def test_tree_harness_ticks_a_whole_tree(executor: ExecutorKind) -> None:
    h = crowded_beacons(executor)
    walkers = []
    for _ in range(6):
        statuses = h.tick()
        assert set(statuses.tolist()) <= {st.SUCCESS, st.FAILURE}
        walkers.append(int((h.bb["role"] == 0).sum()))
    assert walkers[-1] > 0  # beacons that hear 6 beacons leave with a 50 % chance a step
    assert walkers == sorted(walkers)  # walkers fail role_is and stay walkers


def test_both_executors_agree_on_the_same_situation() -> None:
    a, b = crowded_beacons("batched"), crowded_beacons("py_trees")
    for _ in range(5):
        assert a.tick().tolist() == b.tick().tolist()
        assert a.bb["role"].tolist() == b.bb["role"].tolist()


def test_tree_rows_independent_and_copy_only_before_ticking() -> None:
    h = crowded_beacons("batched")
    assert_rows_independent(h, steps=4)
    h.tick()
    with pytest.raises(HarnessError, match="before ticking"):
        h.copy()


def test_tree_errors_are_the_loaders() -> None:
    with pytest.raises(ScenarioError) as err:
        TreeHarness({"sequence": [{"role_is": "becon"}]})
    assert err.value.path == ("trees", "tree", "sequence", 0, "role_is")
    with pytest.raises(ScenarioError, match="unknown subtree"):
        TreeHarness({"subtree": "nowhere"})


def test_set_signal_gives_a_gradient_its_counters_and_a_flood_its_bit() -> None:
    h = NodeHarness("signal_zero_for", {"signal": "g", "steps": 1000}, robots=3,
                    signals={"g": "gradient", "f": "flood"})
    h.set_signal("g", [0, 2, 0], steps=1000)
    assert h.bb["g"].tolist() == [0, 2, 0]
    assert h.bb["g.zero_for"].tolist() == [1000, 0, 1000]
    assert h.bb["g.nonzero_for"].tolist() == [0, 1000, 0]
    assert h.tick().tolist() == [st.SUCCESS, st.FAILURE, st.SUCCESS]
    h.set_signal("g", 0, steps=999, rows=[2])  # one row; the others keep theirs
    assert h.bb["g.zero_for"].tolist() == [1000, 0, 999]
    assert h.tick().tolist() == [st.SUCCESS, st.FAILURE, st.FAILURE]
    assert h.messages()["g"].tolist() == [[0, 2, 0]]  # what the robots send
    h.set_signal("f", [True, False, True])
    assert h.bb["f"].tolist() == [True, False, True] and "f.zero_for" not in h.bb.specs


def test_set_signal_refuses_unknown_signals_and_values_never_held() -> None:
    h = NodeHarness("hold_position", robots=2, signals={"nest_gradient": "gradient"})
    with pytest.raises(ValueError, match=r"no signal 'nest_gradiant'.*did you mean 'nest_gradient'"):
        h.set_signal("nest_gradiant", 1)
    with pytest.raises(ValueError, match="at least one step"):
        h.set_signal("nest_gradient", 1, steps=0)


@pytest.mark.parametrize("executor", ["batched", "py_trees"])
def test_tree_harness_runs_library_trees_with_parameters_set(executor: ExecutorKind) -> None:
    # the sweep tree: every robot a beacon, moving along its spring a*r/r_c - b times the gain 0.5
    def sweep(**params: Any) -> TreeHarness:
        h = TreeHarness({"subtree": {"name": "sweep", "with": params}}, executor=executor, robots=2,
                        signals={"nest_gradient": "gradient"})
        h.place([(0.0, 0.0, 0.0), (1.0, 0.0, 0.0)])
        h.tick()
        return h

    shipped, stiff = sweep(), sweep(spring_a=7.5)
    assert (shipped.bb["role"] == shipped.hardware.roles.index("beacon")).all()
    comm_range = shipped.hardware.comm_range
    assert shipped.bb["cmd_x"][0] == pytest.approx(0.5 * (3.75 / comm_range - 0.25))
    assert stiff.bb["cmd_x"][0] == pytest.approx(0.5 * (7.5 / comm_range - 0.25))
    # a subtree given by hand comes before the library's tree of the same name
    mine = TreeHarness({"subtree": "sweep"}, subtrees={"sweep": "hold_position"}, robots=2)
    mine.tick()
    assert (mine.bb["role"] == mine.hardware.roles.index(mine.hardware.initial_role)).all()


def test_tree_harness_library_errors_are_the_loaders() -> None:
    with pytest.raises(ScenarioError) as err:
        TreeHarness({"subtree": "sweeep"}, signals={"nest_gradient": "gradient"})
    assert "not in the tree library" in str(err.value) and err.value.hint == "sweep"
    with pytest.raises(ScenarioError, match="has no parameter"):
        TreeHarness({"subtree": {"name": "sweep", "with": {"spring_aa": 1.0}}}, signals={"nest_gradient": "gradient"})


@pytest.mark.parametrize("executor", ["batched", "py_trees"])
def test_status_of_names_the_branch_each_robot_ran(executor: ExecutorKind) -> None:
    tree = {"selector": [
        {"label": "at the nest: hold", "sequence": ["at_nest", "hold_position"]},
        "random_walk",
    ]}
    h = TreeHarness(tree, executor=executor, robots=3)
    h.sense(at_nest=[True, False, True])
    h.tick()
    assert h.status_of("at the nest: hold").tolist() == [st.SUCCESS, st.FAILURE, st.SUCCESS]
    assert h.status_of("random_walk").tolist() == [st.INVALID, st.RUNNING, st.INVALID]
    with pytest.raises(KeyError, match=r"no node .* 'holding'.*at the nest: hold"):
        h.status_of("holding")
    twice = TreeHarness({"sequence": ["hold_position", "hold_position"]}, executor=executor)
    with pytest.raises(KeyError, match="2 nodes"):
        twice.status_of("hold_position")


# -- checking node classes ---------------------------------------------------------------------------


def test_check_node_class_lists_what_is_missing() -> None:
    class Undocumented(Node):
        name = "Bad Name"

        class Params(NodeParams):
            x: int = 1

    problems = check_node_class(Undocumented)
    text = "\n".join(problems)
    assert "not snake_case" in text
    assert "no docstring" in text
    assert "Params.x has no description" in text
    assert "does not implement update()" in text


def test_check_node_class_flags_a_name_taken_by_another_class() -> None:
    class Impostor(Node):
        """Claims a library name."""

        name = "at_nest"

        class Params(NodeParams):
            pass

        def update(self, ctx: TickContext, idx: IndexArray) -> np.ndarray:
            return np.full(len(idx), st.SUCCESS, dtype=np.int8)

    assert any("already registered" in p for p in check_node_class(Impostor))
    assert check_node_class(BadStatus) == []


# -- the worked example in docs/behaviors.md runs as written ----------------------------------------


def test_docs_worked_example_runs() -> None:
    text = DOCS.read_text(encoding="utf-8")
    section = text.split("## Writing and testing your own node", 1)[1]
    blocks = re.findall(r"```python\n(.*?)```", section, flags=re.S)
    assert len(blocks) >= 2
    # a module of its own, importable by name: the example compiles a kernel, and numba's on-disk cache
    # finds a cached kernel's globals by importing its module
    module = types.ModuleType("docs_example")
    sys.modules["docs_example"] = module
    namespace: dict[str, Any] = module.__dict__
    for block in blocks:
        exec(compile(block, str(DOCS), "exec", dont_inherit=True), namespace)  # as written: no future imports
    for name, fn in list(namespace.items()):
        if name.startswith("test_") and callable(fn):
            fn()
