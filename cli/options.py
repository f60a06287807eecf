"""Options and arguments shared by several commands, declared once as ``Annotated`` aliases.

A command that takes a scenario writes ``scenario: ScenarioArg``; every command spells ``--set``,
``--seed`` or ``--json`` the same way and documents it with the same words.

Numeric flags are checked against a :class:`Limit`, and a flag that stands for a scenario key
takes that key's limits from the scenario model itself (:meth:`Limit.of`): ``--steps`` cannot
ask for more than the 10,000,000 steps ``steps:`` allows, and the number is written once, in
:mod:`swarmbt.scenario.model`. A value out of range is bad input: one ``error:`` line, exit 2
(:class:`FlagError`), raised while the flags are parsed, before anything is loaded or run (only
the last seed of a run, which may be the scenario's seed plus ``--runs``, waits for the scenario:
:func:`check_seeds`).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from enum import StrEnum
from pathlib import Path
from typing import Annotated, Any

import typer
from pydantic import BaseModel

from swarmbt.errors import SwarmBTError
from swarmbt.experiments.sweepfile import SeedRange
from swarmbt.scenario.model import Scenario, SwarmSpec

DEBUG_KEY = "swarmbt.debug"


class FlagError(SwarmBTError):
    """A command-line flag's value is outside what it accepts (bad input: exit code 2)."""


Number = int | float


@dataclass(frozen=True)
class Limit:
    """The range a numeric flag accepts, and where that range comes from (named in errors).

    ``ge``/``gt``/``le``/``lt`` are pydantic's bounds (at least, above, at most, below); ``source``
    completes "the limit of ...", e.g. "the scenario key 'steps'".
    """

    ge: Number | None = None
    gt: Number | None = None
    le: Number | None = None
    lt: Number | None = None
    source: str = ""

    @classmethod
    def of(cls, model: type[BaseModel], name: str, source: str, **overrides: Number | None) -> Limit:
        """The bounds declared on ``model``'s field ``name``, with ``overrides`` replacing some.

        Reading the bounds from the model keeps one definition: a flag and the key it stands for
        cannot drift apart.
        """
        bounds: dict[str, Number | None] = {}
        for item in model.model_fields[name].metadata:
            for bound in ("ge", "gt", "le", "lt"):
                value = getattr(item, bound, None)
                if isinstance(value, int | float):
                    bounds[bound] = value
        bounds.update(overrides)
        return cls(**bounds, source=source)

    def problem(self, value: Number) -> str | None:
        """What is wrong with ``value`` ("must be at most 10000000"), or ``None`` when it is fine."""
        if isinstance(value, float) and not math.isfinite(value):
            return "must be a finite number"
        if self.ge is not None and value < self.ge:
            return f"must be at least {self.ge}"
        if self.gt is not None and value <= self.gt:
            return f"must be greater than {self.gt}"
        if self.le is not None and value > self.le:
            return f"must be at most {self.le}"
        if self.lt is not None and value >= self.lt:
            return f"must be less than {self.lt}"
        return None

    def check(self, flag: str, value: Number) -> None:
        """Raise :class:`FlagError` naming ``flag`` when ``value`` is out of range."""
        problem = self.problem(value)
        if problem is not None:
            raise FlagError(f"{flag}: {problem}, got {_number(value)}{self.where()}")

    def where(self) -> str:
        """`` (the limit of SOURCE)``, or nothing for a limit of the flag's own."""
        return f" (the limit of {self.source})" if self.source else ""

    def describe(self) -> str:
        """The range in words, for help texts: "1 to 10000000", "at least 0.1", "above 0".

        Whole-number bounds are shown inclusive (``lt=2**48`` as "… to 281474976710655").
        """
        low: str | None = None
        if self.ge is not None:
            low = f"{self.ge}"
        elif isinstance(self.gt, int):
            low = f"{self.gt + 1}"
        elif self.gt is not None:
            low = f"above {self.gt}"
        high: str | None = None
        if self.le is not None:
            high = f"{self.le}"
        elif isinstance(self.lt, int):
            high = f"{self.lt - 1}"
        elif self.lt is not None:
            high = f"below {self.lt}"
        if low is not None and high is not None:
            return f"{low} to {high}"
        if low is not None:
            return low if low.startswith("above") else f"at least {low}"
        if high is not None:
            return high if high.startswith("below") else f"at most {high}"
        return "any number"


def _number(value: Number) -> str:
    """``10``, ``0.5``, ``1e+30``, ``nan``: a number as typed, without a float's trailing ``.0``."""
    return f"{value:g}" if isinstance(value, float) else str(value)


def checked(limit: Limit) -> Callable[[typer.CallbackParam, Any], Any]:
    """A typer option callback that checks the flag's value against ``limit`` (``None`` passes)."""

    def callback(param: typer.CallbackParam, value: Any) -> Any:
        if value is not None:
            flag = max(param.opts, key=len) if param.opts else f"--{param.name}"
            limit.check(flag, value)
        return value

    return callback


SEED = Limit.of(Scenario, "seed", "the scenario key 'seed'")
"""Every seed a world is run with, as a scenario's ``seed:``."""
STEPS = Limit.of(Scenario, "steps", "the scenario key 'steps'")
"""A step cap, as a scenario's ``steps:``."""
STEP = Limit.of(Scenario, "steps", "the scenario key 'steps'", ge=0)
"""A step to stop at: 0 (the start) to the largest step cap."""
RUNS = Limit.of(SeedRange, "count", "a sweep's seed count")
"""A number of worlds (one per seed, seeds in a row), as a sweep's seed count."""
ROBOTS = Limit.of(SwarmSpec, "robots", "the scenario key 'swarm.robots'")
"""Robots in one world, as a scenario's ``swarm.robots``."""


def check_seeds(first: int, runs: int, *, given: bool = True) -> None:
    """Raise :class:`FlagError` unless every seed ``first … first + runs - 1`` is a valid seed.

    Checked after the flags are parsed, because the last seed depends on ``--runs`` and on
    ``--seed`` or, without it (``given`` False), on the scenario's ``seed:``.
    """
    last = first + runs - 1
    problem = SEED.problem(last)
    if problem is not None:
        start = f"--seed {first}" if given else f"the scenario's seed {first}"
        raise FlagError(f"--runs {runs} from {start}: the last seed, {last}, {problem}{SEED.where()}")


class Executor(StrEnum):
    """How trees are ticked: all robots in one pass (``batched``) or one py_trees tree per robot."""

    batched = "batched"
    py_trees = "py_trees"


def _set_debug(ctx: typer.Context, value: bool) -> bool:
    """Record ``--debug`` where the error handler finds it (the context meta is shared by all levels)."""
    if value:
        ctx.meta[DEBUG_KEY] = True
    return value


ScenarioArg = Annotated[
    Path,
    typer.Argument(
        help="Scenario YAML file, or the name of a shipped scenario (swarmbt scenarios lists them).",
        show_default=False, metavar="SCENARIO",
    ),
]
SetOpt = Annotated[
    list[str] | None,
    typer.Option(
        "--set",
        "-s",
        help="Override a scenario key before validation: dotted.key=value, value parsed as YAML "
        "(repeatable; list items by index, e.g. phases.gradient.switch.0.when.zero_for=5).",
        metavar="KEY=VALUE",
        show_default=False,
    ),
]
SeedOpt = Annotated[
    int | None,
    typer.Option(
        "--seed",
        help=f"Seed of the first world, {SEED.describe()} (default: the scenario's seed).",
        callback=checked(SEED),
        show_default=False,
    ),
]
RunsOpt = Annotated[
    int,
    typer.Option(
        "--runs", "-n", help=f"Number of worlds, {RUNS.describe()}; seeds SEED … SEED+RUNS-1.", callback=checked(RUNS)
    ),
]
StepsOpt = Annotated[
    int | None,
    typer.Option(
        "--steps",
        help=f"Step cap, {STEPS.describe()} (default: the scenario's steps).",
        callback=checked(STEPS),
        show_default=False,
    ),
]
ExecutorOpt = Annotated[
    Executor,
    typer.Option(
        "--executor", help="Tree executor: batched (fast) or py_trees (the reference).", case_sensitive=False
    ),
]
JsonOpt = Annotated[
    bool,
    typer.Option("--json", help="Print exactly one JSON document on stdout instead of tables."),
]
DebugOpt = Annotated[
    bool,
    typer.Option("--debug", help="Show the full traceback when something fails.", callback=_set_debug),
]
PhaseOpt = Annotated[
    str | None,
    typer.Option("--phase", "-p", help="Show only this phase's tree.", show_default=False),
]
