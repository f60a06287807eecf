"""Options and arguments shared by several commands, declared once as ``Annotated`` aliases.

A command that takes a scenario writes ``scenario: ScenarioArg``; every command spells ``--set``,
``--seed`` or ``--json`` the same way and documents it with the same words.
"""

from __future__ import annotations

from enum import StrEnum
from pathlib import Path
from typing import Annotated

import typer

DEBUG_KEY = "swarmbt.debug"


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
    typer.Argument(help="Scenario YAML file.", show_default=False, metavar="SCENARIO"),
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
        "--seed", help="Seed of the first world (default: the scenario's seed).", min=0, show_default=False
    ),
]
RunsOpt = Annotated[
    int,
    typer.Option("--runs", "-n", help="Number of worlds; seeds SEED … SEED+RUNS-1.", min=1),
]
StepsOpt = Annotated[
    int | None,
    typer.Option("--steps", help="Step cap (default: the scenario's steps).", min=1, show_default=False),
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
