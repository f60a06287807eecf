"""Scenario commands: ``validate`` (load and check only), ``tree`` (show the trees), ``schema``."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import typer
from rich.text import Text

from swarmbt.errors import ScenarioError, did_you_mean
from swarmbt.scenario.model import json_schema

from . import output
from .common import load
from .options import DebugOpt, JsonOpt, PhaseOpt, ScenarioArg, SetOpt


def validate(
    scenario: ScenarioArg, overrides: SetOpt = None, as_json: JsonOpt = False, debug: DebugOpt = False
) -> None:
    """Load and check SCENARIO without running it.

    Checks the format, extends, overrides, phases, signals, faults and every phase's tree in one
    pass, and reports every mistake it finds, each once. Prints OK and any warnings (unreachable
    phases); exits with 2 on an error, naming the file, line and column. With `--json`, one
    document: `{"ok", "scenario", "errors": [{"file", "line", "column", "path", "message", "hint"}],
    "warnings": [...]}` (exit 2 when there are errors).

    Example: `swarmbt validate scenarios/adaptive.yaml --set swarm.robots=40`
    """
    if as_json:
        _validate_json(scenario, overrides)
        return
    loaded = load(scenario, overrides)
    model = loaded.model
    phases = model.phases.phases
    line = Text.assemble(
        ("OK", "bold green"),
        f" {scenario}: scenario '{model.name}', {len(phases)} phase{'s' if len(phases) != 1 else ''} "
        f"({', '.join(phases)}; initial {model.phases.initial}), {len(model.signals)} "
        f"signal{'s' if len(model.signals) != 1 else ''}, trees: {', '.join(sorted(loaded.trees))}; "
        f"content hash {loaded.content_hash[:12]}",
    )
    output.out().print(line, soft_wrap=True)


def _validate_json(scenario: Path, overrides: list[str] | None) -> None:
    """``validate --json``: the errors (or none) and warnings as one document on stdout."""
    import warnings as _warnings

    from swarmbt.errors import ScenarioWarning
    from swarmbt.scenario.explain import ScenarioErrors
    from swarmbt.scenario.loader import load_scenario

    document: dict[str, Any] = {"ok": True, "scenario": str(scenario), "errors": [], "warnings": []}
    try:
        with _warnings.catch_warnings():
            _warnings.simplefilter("ignore", ScenarioWarning)
            loaded = load_scenario(scenario, list(overrides or ()))
    except ScenarioError as exc:
        found = list(exc.errors) if isinstance(exc, ScenarioErrors) else [exc]
        document["ok"] = False
        document["errors"] = [e.to_json() for e in found]
        if isinstance(exc, ScenarioErrors) and exc.omitted:
            document["omitted"] = exc.omitted
        output.print_json(document)
        raise typer.Exit(2) from None
    document["warnings"] = list(loaded.warnings)
    document["content_hash"] = loaded.content_hash
    output.print_json(document)


def tree(
    scenario: ScenarioArg, phase: PhaseOpt = None, overrides: SetOpt = None, debug: DebugOpt = False
) -> None:
    """Show the behaviour tree of every phase of SCENARIO (or of one phase with --phase).

    Example: `swarmbt tree scenarios/adaptive.yaml --phase sweeper`
    """
    from swarmbt.bt.display import render_tree

    loaded = load(scenario, overrides)
    phases = loaded.model.phases.phases
    if phase is not None and phase not in phases:
        raise ScenarioError(
            f"--phase {phase}: no phase '{phase}' in {scenario} (phases: {', '.join(phases)})",
            hint=did_you_mean(phase, phases),
        )
    chosen = [phase] if phase is not None else list(phases)
    blocks = []
    for name in chosen:
        tree_name = phases[name].tree
        blocks.append(render_tree(loaded.trees[tree_name], title=f"phase {name}: tree {tree_name}"))
    output.print_text("\n\n".join(b.rstrip("\n") for b in blocks))


def schema() -> None:
    """Print the JSON Schema of the scenario format on stdout (for editors and validators).

    Example: `swarmbt schema > swarmbt-scenario.schema.json`
    """
    output.print_json(json_schema())


def scenarios(as_json: JsonOpt = False) -> None:
    """List the scenarios that ship with swarmbt: each runs by its name from any folder.

    `swarmbt run adaptive` runs the shipped adaptive scenario; a file of your own may say `extends:
    paper` to build on the shipped include. A file of that name in the current folder wins over
    a shipped one.

    Example: `swarmbt scenarios --json`
    """
    from rich.table import Table

    from swarmbt.scenario import shipped

    items = shipped.shipped()
    if as_json:
        output.print_json({"scenarios": [
            {"name": s.name, "kind": s.kind, "description": s.description, "path": str(s.path)} for s in items
        ]})
        return
    table = Table(box=None, show_edge=False, pad_edge=False)
    table.add_column("name", style="bold", no_wrap=True)
    table.add_column("kind", no_wrap=True)
    table.add_column("what it does")
    for s in items:
        table.add_row(s.name, s.kind, s.description)
    output.out().print(table)
