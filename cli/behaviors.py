"""``swarmbt behaviors``: the behaviour-node registry, as a table or as JSON."""

from __future__ import annotations

import json
from typing import Annotated, Any

import typer
from rich.table import Table
from rich.text import Text

from swarmbt.bt.node import REGISTRY
from swarmbt.errors import Location, ScenarioError, did_you_mean

from . import output
from .options import DebugOpt, JsonOpt


def describe_all() -> list[dict[str, Any]]:
    """Every registered node's description (name, kind, doc, parameters), sorted by name."""
    return [cls.describe() for cls in REGISTRY.classes()]


def _params_text(params: list[dict[str, Any]], primary: str | None) -> Text:
    text = Text()
    for i, p in enumerate(params):
        if i:
            text.append("\n")
        text.append(str(p["name"]), style="bold")
        text.append(f": {p['type']}")
        if p.get("required"):
            text.append(" (required)", style="italic")
        else:
            text.append(f" = {json.dumps(p.get('default'))}")
        if p["name"] == primary:
            text.append(" [primary]", style="dim")
        if p.get("description"):
            text.append(f" — {p['description']}", style="dim")
    if not params:
        text.append("—", style="dim")
    return text


NameArg = Annotated[
    str | None,
    typer.Argument(help="One node's name: show only it (all of its documentation).", show_default=False,
                   metavar="NAME"),
]


def behaviors(name: NameArg = None, as_json: JsonOpt = False, debug: DebugOpt = False) -> None:
    """List the behaviour nodes that trees can use, or show one of them (NAME).

    For each node: its name, its kind (condition or action), its parameters with types and
    defaults, and what it does. With NAME, that node alone, with its whole documentation; with
    `--json`, its description as one JSON object.

    Example: `swarmbt behaviors --json`, `swarmbt behaviors move_along_force`
    """
    if name is not None:
        _show_one(name, as_json=as_json)
        return
    described = describe_all()
    if as_json:
        output.print_json(described)
        return
    table = Table(title=f"{len(described)} behaviour nodes", show_lines=True)
    table.add_column("name", style="bold cyan", no_wrap=True)
    table.add_column("kind")
    table.add_column("parameters")
    table.add_column("doc")
    for d in described:
        params = _params_text(d["params"], d.get("primary"))
        table.add_row(Text(d["name"]), Text(d["kind"]), params, Text(d["doc"]))
    output.out().print(table)


def _show_one(name: str, *, as_json: bool) -> None:
    """One node: its JSON description, or a short page (name, kind, parameters, documentation)."""
    if name not in REGISTRY:
        raise ScenarioError(f"no behaviour node named '{name}'", location=Location("NAME"),
                            hint=did_you_mean(name, REGISTRY.names()))
    described = REGISTRY.get(name).describe()
    if as_json:
        output.print_json(described)
        return
    console = output.out()
    console.print(Text.assemble((described["name"], "bold cyan"), f"  ({described['kind']})"), soft_wrap=True)
    console.print(Text("parameters:", style="bold"))
    console.print(_params_text(described["params"], described.get("primary")))
    console.print(Text(""))
    console.print(Text(described["doc"]), soft_wrap=True)
