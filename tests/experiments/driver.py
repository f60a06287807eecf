"""The experiment commands as a stand-alone program, for tests that must kill a real process.

Run as ``python driver.py sweep FILE ...``; the commands are registered exactly as the swarmbt app
registers them, under the same error handling (exit codes 0/1/2).
"""

from __future__ import annotations

import typer

from swarmbt.cli import experiments
from swarmbt.cli.app import SwarmBTGroup


def build() -> typer.Typer:
    app = typer.Typer(cls=SwarmBTGroup, add_completion=False, pretty_exceptions_enable=False)
    experiments.register(app)
    return app


if __name__ == "__main__":
    build()(prog_name="swarmbt")
