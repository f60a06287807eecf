"""The ``swarmbt`` typer app: command registration and the mapping of errors to exit codes.

Adding a command is one import and one ``app.command()`` line below; the command's module holds
its function, whose docstring is its ``--help``. Commands raise, they do not exit: the group class
:class:`SwarmBTGroup` catches what a command raises and turns it into a one-line message on stderr
and an exit code, so every command, present and future, behaves the same:

* 0 -- success;
* 2 -- bad input: a scenario, tree or sweep file that does not load (:class:`ScenarioError`), a
  results database that cannot be used, a missing optional dependency, a numeric flag out of its
  range (:class:`~swarmbt.cli.options.FlagError`), or a bad option (typer's own usage errors already
  exit with 2);
* 1 -- anything else, including bugs.

No traceback is shown unless ``--debug`` is given (on the command or before it).
"""

from __future__ import annotations

import os
import sys
from typing import Annotated, Any

import typer
from typer.core import TyperGroup

from swarmbt.errors import MissingExtraError, ResultsError, ScenarioError, SwarmBTError
from swarmbt.version import __version__

from . import behaviors, bench, experiments, output, pictures, run, scenario, trace, trees, view
from .options import DEBUG_KEY, DebugOpt, FlagError

BAD_INPUT: tuple[type[SwarmBTError], ...] = (ScenarioError, ResultsError, MissingExtraError, FlagError)
"""Errors that mean "fix your input", exit code 2. Other errors exit with 1."""

EXIT_OK, EXIT_FAILURE, EXIT_BAD_INPUT = 0, 1, 2


def report(exc: BaseException, *, debug: bool) -> int:
    """Print ``exc`` for a person and return its exit code."""
    if debug:
        output.err().print_exception(show_locals=False)
    if isinstance(exc, BAD_INPUT):
        output.error(str(exc))
        return EXIT_BAD_INPUT
    if isinstance(exc, SwarmBTError):
        output.error(str(exc))
        return EXIT_FAILURE
    hint = "" if debug else " (rerun with --debug for the traceback)"
    output.error(f"internal error: {type(exc).__name__}: {exc}{hint}")
    return EXIT_FAILURE


class SwarmBTGroup(TyperGroup):
    """The root command group: runs a subcommand and maps whatever it raises to an exit code."""

    def invoke(self, ctx: Any) -> Any:
        try:
            return super().invoke(ctx)
        except (typer.Exit, typer.Abort, typer.TyperException, BrokenPipeError):
            raise  # typer's own exits and usage errors (exit code 2) keep their behaviour
        except Exception as exc:
            code = report(exc, debug=bool(ctx.meta.get(DEBUG_KEY)))
            raise typer.Exit(code) from None


app = typer.Typer(
    name="swarmbt",
    cls=SwarmBTGroup,
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
    rich_markup_mode="markdown",
    context_settings={"help_option_names": ["-h", "--help"]},
)


def _version(value: bool) -> None:
    if value:
        output.print_text(f"swarmbt {__version__}")
        raise typer.Exit(EXIT_OK)


@app.callback()
def root(
    debug: DebugOpt = False,
    version: Annotated[
        bool, typer.Option("--version", help="Print the version and exit.", callback=_version, is_eager=True)
    ] = False,
) -> None:
    """Robot-swarm foraging with colony-level algorithm switching, after Hoff, Wood & Nagpal (2010).

    Example: `swarmbt run scenarios/adaptive.yaml --runs 10`
    """


app.command("run")(run.run)
app.command("validate")(scenario.validate)
app.command("tree")(scenario.tree)
app.command("schema")(scenario.schema)
app.command("scenarios")(scenario.scenarios)
app.command("behaviors")(behaviors.behaviors)
app.command("snapshot")(pictures.snapshot)
app.command("animate")(pictures.animate)
app.command("trace")(trace.trace)
app.command("view")(view.view)
app.command("sweep")(experiments.sweep)
app.command("report")(experiments.report)
app.command("reproduce")(experiments.reproduce)
app.command("bench")(bench.bench)
app.add_typer(trees.app, name="trees")


def main() -> None:
    """Console-script entry point: run the app; exit 0, 1 or 2 (see the module docstring)."""
    try:
        app(prog_name="swarmbt")
    except SystemExit:
        raise
    except BrokenPipeError:
        # The reader went away (``swarmbt behaviors | head``): stop quietly, and keep Python from
        # complaining again when it flushes stdout at exit.
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        sys.exit(EXIT_FAILURE)
    except Exception as exc:  # anything raised outside a command, e.g. while parsing options
        sys.exit(report(exc, debug="--debug" in sys.argv[1:]))


if __name__ == "__main__":  # pragma: no cover
    main()
