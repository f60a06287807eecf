"""What a run reports: one :class:`RunResult` per world and a :class:`RunReport` per command.

The JSON form is a contract (docs/contracts.md): ``{"scenario", "runs": [{"seed", "found", "time_found",
"returned", "return_rate", "found_in_phase", "phases", "state_digest", ...}], "summary",
"provenance"}``; ``provenance`` says what computed the runs (:mod:`swarmbt.provenance`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

from swarmbt.provenance import provenance

RUN_COLUMNS = ("seed", "found", "time_found", "returned", "return_rate", "found_in_phase", "phases",
                "state_digest", "steps_run", "switches", "faults", "settling", "phase_changes", "stopped_by",
                "food")
"""The keys of each run in ``run --json``, in order (and the columns of :meth:`RunReport.to_pandas`)."""


@dataclass(frozen=True)
class RunResult:
    """The outcome of one world.

    ``time_found`` is the step at which a robot first touched the food (``None`` if never);
    ``return_rate`` is food units delivered per step between then and the end of the run
    (``None`` if food was never found); ``phases`` maps each phase to the first and last step at
    which a robot entered it, their spread and how many robots did. ``switches`` lists each colony
    switch that happened (``from`` → ``to``): the steps the first and the last robot took it, the
    spread between them, how many robots took it and how many were left behind in ``from`` at the
    end (:class:`swarmbt.world.metrics.SwitchStats`), one entry per *occurrence* of a switch, each
    with its ``occurrence`` index (0, 1, ... per ``from`` → ``to`` pair): a colony that switches
    back and forth lists each time. ``phase_changes`` is ``{"max", "mean"}``: the most phase
    switches any robot made, and the mean over the robots, so an oscillating colony shows.
    ``faults`` lists each robot a fault struck,
    ``{"mode", "robot", "step"}`` (one entry per robot and mode, at the first step it was struck);
    ``settling`` each gradient's settling after a strike, ``{"signal", "after", "steps"}``
    (:mod:`swarmbt.world.settling`). Both are empty for a scenario without faults.
    ``stopped_by`` names what stopped the world: ``steps`` (the cap) or the stop rule that held
    (``after_found``, ``returned``, ``food_gone``, ``quiet_for``). ``food`` has one entry per food
    source, in the scenario's order: ``{"source", "found", "returned", "units_left"}`` -- the
    source's index, the first step a robot touched it (``None``: never), the units from it dropped
    at the nest, and the units it has left (``None`` for an endless source).
    """

    seed: int
    found: bool
    time_found: int | None
    returned: int
    return_rate: float | None
    found_in_phase: str | None
    phases: dict[str, dict[str, Any]]
    state_digest: str
    steps_run: int
    switches: list[dict[str, Any]] = field(default_factory=list)
    faults: list[dict[str, Any]] = field(default_factory=list)
    settling: list[dict[str, Any]] = field(default_factory=list)
    phase_changes: dict[str, Any] = field(default_factory=lambda: {"max": 0, "mean": 0.0})
    stopped_by: str | None = None
    food: list[dict[str, Any]] = field(default_factory=list)

    def to_json(self) -> dict[str, Any]:
        return {
            "seed": self.seed,
            "found": self.found,
            "time_found": self.time_found,
            "returned": self.returned,
            "return_rate": self.return_rate,
            "found_in_phase": self.found_in_phase,
            "phases": self.phases,
            "state_digest": self.state_digest,
            "steps_run": self.steps_run,
            "switches": self.switches,
            "faults": self.faults,
            "settling": self.settling,
            "phase_changes": self.phase_changes,
            "stopped_by": self.stopped_by,
            "food": self.food,
        }


def _mean_sd(values: list[float]) -> tuple[float | None, float | None]:
    if not values:
        return None, None
    mean = sum(values) / len(values)
    if len(values) < 2:
        return mean, 0.0
    var = sum((v - mean) ** 2 for v in values) / (len(values) - 1)
    return mean, math.sqrt(var)


@dataclass(frozen=True)
class RunReport:
    """Every world of one ``swarmbt run``."""

    scenario: str
    runs: list[RunResult] = field(default_factory=list)
    executor: str = "batched"
    identity: dict[str, Any] = field(default_factory=dict)
    """What ran: ``scenario_path``, ``scenario_hash`` and ``overrides``
    (:meth:`~swarmbt.scenario.loader.LoadedScenario.identity`), placed after ``scenario``."""

    def summary(self) -> dict[str, Any]:
        found = [r for r in self.runs if r.found]
        t_mean, t_sd = _mean_sd([float(r.time_found) for r in found if r.time_found is not None])
        rr_mean, rr_sd = _mean_sd([r.return_rate for r in found if r.return_rate is not None])
        by_phase: dict[str, int] = {}
        for r in found:
            if r.found_in_phase is not None:
                by_phase[r.found_in_phase] = by_phase.get(r.found_in_phase, 0) + 1
        return {
            "runs": len(self.runs),
            "found": len(found),
            "success_rate": len(found) / len(self.runs) if self.runs else None,
            "time_found_mean": t_mean,
            "time_found_sd": t_sd,
            "returned_mean": (sum(r.returned for r in self.runs) / len(self.runs)) if self.runs else None,
            "return_rate_mean": rr_mean,
            "return_rate_sd": rr_sd,
            "found_in_phase": by_phase,
            "executor": self.executor,
        }

    def to_pandas(self) -> Any:
        """One row per run, the ``run --json`` run keys as columns, in seed order (needs pandas).

        ``phases`` (a dict per run) and ``switches`` (a list per run) stay Python objects in their
        cells, exactly as in the JSON; ``time_found`` is a nullable integer column (``<NA>`` when
        the food was never found), ``return_rate`` a float column (NaN likewise).
        """
        from swarmbt.timeseries import require_pandas

        pd = require_pandas("a run report as a DataFrame")
        frame = pd.DataFrame.from_records([r.to_json() for r in self.runs], columns=list(RUN_COLUMNS))
        frame["time_found"] = frame["time_found"].astype("Int64")
        frame["return_rate"] = frame["return_rate"].astype("float64")
        return frame

    def to_json(self) -> dict[str, Any]:
        return {
            "scenario": self.scenario,
            **self.identity,
            "runs": [r.to_json() for r in self.runs],
            "summary": self.summary(),
            "provenance": provenance(),
        }
