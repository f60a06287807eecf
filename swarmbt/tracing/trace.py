"""Running one world with robots traced: what ``swarmbt trace`` and ``swarmbt.trace`` do.

The world runs to the last traced step (the step cap of the window, as ``run --steps B`` would), so
the traced run is the run of ``swarmbt run --seed S --steps B``, the same state digest included.
Records are filtered by ``--when`` after the run (:mod:`swarmbt.tracing.when`); the condition is
checked against the scenario before the first step, so a typo costs nothing.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

from swarmbt.errors import Location, ScenarioError
from swarmbt.results import RunResult
from swarmbt.tracing.record import TraceRecorder
from swarmbt.tracing.when import Vocabulary, parse_when

if TYPE_CHECKING:
    from swarmbt.scenario.loader import LoadedScenario
    from swarmbt.sim import Simulation

Window = tuple[int, int | None]
"""The first and last step traced (``None``: to the scenario's step cap)."""


def parse_window(text: str | tuple[int, int | None] | None) -> Window:
    """``"A:B"``, ``"A:"``, ``":B"`` or ``"N"`` (that step alone) as (first, last); ``None`` is every step.

    Steps count from 1: step 0 is the start, before the first tick.
    """
    if text is None:
        return (1, None)
    if isinstance(text, tuple):
        first, last = text
    else:
        raw = text.strip()
        head, sep, tail = raw.partition(":")
        try:
            first = int(head) if head.strip() else 1
            last = (int(tail) if tail.strip() else None) if sep else first
        except ValueError:
            raise _window_error(f"'{text}' is not a step window: write A:B (steps A to B), A: or :B") from None
    if isinstance(first, bool) or not isinstance(first, int) or first < 1:
        raise _window_error(f"the first step must be at least 1 (step 0 is the start, before any tick), got {first}")
    if last is not None and (isinstance(last, bool) or not isinstance(last, int) or last < first):
        raise _window_error(f"the last step ({last}) must be a whole number no earlier than the first ({first})")
    return (first, last)


def _window_error(message: str) -> ScenarioError:
    return ScenarioError(message, location=Location("--steps"))


@dataclass(frozen=True)
class Trace:
    """A traced run: the scenario's name, the world's seed, the kept records and the world's result."""

    scenario: str
    seed: int
    records: list[dict[str, Any]]
    result: RunResult
    identity: dict[str, Any] = field(default_factory=dict)
    """What ran: ``scenario_path``, ``scenario_hash`` and ``overrides``, as in ``run --json``."""

    def to_json(self) -> dict[str, Any]:
        """The ``trace --json`` document."""
        return {"scenario": self.scenario, **self.identity, "seed": self.seed, "records": self.records}


def vocabulary(sim: Simulation, recorder: TraceRecorder) -> Vocabulary:
    """What a ``--when`` condition may name in this simulation."""
    nodes = {name for table in recorder.tables for row in table for name in (row.name, row.path)}
    return Vocabulary(keys=list(sim.bb), roles=sim.scenario.swarm.roles, phases=sim.machine.names,
                      nodes=sorted(nodes))


def trace_scenario(loaded: LoadedScenario, robots: Sequence[int], *, seed: int | None = None,
                   steps: str | Window | None = None, when: str | None = None,
                   executor: str = "batched") -> Trace:
    """Run one world of ``loaded`` (seed ``seed``, default the scenario's) and trace ``robots``."""
    from swarmbt.sim import Simulation

    if not robots:
        raise ScenarioError("name at least one robot to trace", location=Location("--robot"))
    first, last = parse_window(steps)
    cap = loaded.model.steps if last is None else last
    world_seed = loaded.model.seed if seed is None else seed
    sim = Simulation(loaded.model, loaded.trees, [world_seed], executor=executor, steps=cap)
    recorder = TraceRecorder(robots, first=first, last=cap)
    recorder.attach(sim)
    test = None if when is None else parse_when(when, vocabulary(sim, recorder))
    sim.run()
    records = list(recorder.records())
    if test is not None:
        previous = {i: recorder.before_of(i) for i in range(len(recorder.robots))}
        kept = []
        for k, record in enumerate(records):
            i = k % len(recorder.robots)
            if test(record, previous[i]):
                kept.append(record)
            previous[i] = record["blackboard"]
        records = kept
    return Trace(loaded.model.name, world_seed, records, sim.results()[0], loaded.identity())
