"""Where the CLI writes: rich consoles for tables, plain writes for JSON and machine-read text.

Consoles are created per call, not at import, so that whatever ``sys.stdout``/``sys.stderr`` is at
the time (a terminal, a pipe, a test runner's buffer) receives the output. Messages that contain
user text are printed as :class:`rich.text.Text`, never as markup, so a key path like
``switch[0]`` is printed as written.
"""

from __future__ import annotations

import json
import sys
from collections.abc import Iterable
from typing import Any

from rich.console import Console
from rich.text import Text


def out(width: int | None = None) -> Console:
    """The console on stdout (tables and summaries); ``width`` overrides the terminal's (or, for a
    file or a pipe, the default 80 columns)."""
    return Console(file=sys.stdout, highlight=False, width=width)


def err() -> Console:
    """The console on stderr (errors, warnings, progress)."""
    return Console(file=sys.stderr, highlight=False)


def print_json(document: Any) -> None:
    """One JSON document on stdout, nothing else."""
    sys.stdout.write(json.dumps(document, indent=2, allow_nan=False) + "\n")
    sys.stdout.flush()


def print_text(text: str) -> None:
    """Plain text on stdout, exactly as given (rendered trees, schemas)."""
    sys.stdout.write(text if text.endswith("\n") else text + "\n")
    sys.stdout.flush()


def error(message: str) -> None:
    """``error: <message>`` on stderr; each line of a multi-line message keeps its own line."""
    console = err()
    for line in message.splitlines() or [""]:
        console.print(Text.assemble(("error: ", "bold red"), line), soft_wrap=True)


def warnings(messages: Iterable[str]) -> None:
    """``warning: <message>`` on stderr, one line each."""
    console = err()
    for message in messages:
        console.print(Text.assemble(("warning: ", "bold yellow"), message), soft_wrap=True)
