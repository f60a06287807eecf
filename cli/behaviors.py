"""``swarmbt behaviors``: the behaviour-node registry, as a table or as JSON."""

from __future__ import annotations

import json
from typing import Any

from rich.table import Table
from rich.text import Text

from swarmbt.bt.node import REGISTRY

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


def behaviors(as_json: JsonOpt = False, debug: DebugOpt = False) -> None:
    """List the behaviour nodes that trees can use.

    For each node: its name, its kind (condition or action), its parameters with types and
    defaults, and what it does.

    Example: `swarmbt behaviors --json`
    """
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
