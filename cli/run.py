"""``swarmbt run``: run worlds of a scenario and summarise them (rich tables, or one JSON document).

A long run shows a progress bar with an ETA on stderr when stderr is a terminal (never with
``--json``). SIGINT or SIGTERM stops the run between two steps: the worlds that had finished are
printed as usual (with ``--json``: the usual document plus ``"interrupted": true``) and the exit
code is 130 (docs/contracts.md).
"""

from __future__ import annotations

import enum
import math
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Annotated, Any

import typer
from rich import box
from rich.measure import Measurement
from rich.table import Table
from rich.text import Text

from swarmbt import allocator
from swarmbt.errors import Location, ScenarioError
from swarmbt.results import RunReport
from swarmbt.scenario.loader import LoadedScenario

from . import output
from . import progress as bars
from .common import load, stop_on_signals
from .options import (
    DebugOpt,
    Executor,
    ExecutorOpt,
    JsonOpt,
    RunsOpt,
    ScenarioArg,
    SeedOpt,
    SetOpt,
    StepsOpt,
    check_seeds,
)
from .progress import BatchProgress

LONG_RUN = 20_000
"""World-steps (runs × step cap) above which a progress bar is shown on a terminal."""

EXIT_INTERRUPTED = 130
"""Exit code of a run stopped by SIGINT or SIGTERM (128 + SIGINT, as shells report Ctrl-C)."""

SeriesOpt = Annotated[
    Path | None,
    typer.Option(
        "--series",
        help="Also write a time series to FILE (.csv, or .parquet with the parquet extra): one row per "
        "world per recorded step; robots per phase and role, carrying, delivered, signal holders.",
        metavar="FILE",
        show_default=False,
    ),
]
SeriesEveryOpt = Annotated[
    str | None,
    typer.Option(
        "--series-every",
        help="Record the series every K steps (default 1); step 0 and each world's last step always.",
        metavar="K",
        show_default=False,
    ),
]


def series_every(text: str | None, series: Path | None) -> int:
    """The stride ``--series-every`` asks for (1 when not given), checked as a one-line bad-input error.

    The flag is read as text and checked here, not by typer, so a bad value ("0", "2.5", "x") gets
    the same single ``error:`` line as any other bad input rather than a usage box.
    """
    if text is None:
        return 1
    where = Location("--series-every")
    if series is None:
        raise ScenarioError("is only meaningful with --series FILE", location=where)
    try:
        every = int(text.strip())
    except ValueError:
        raise ScenarioError(f"must be a whole number of steps, at least 1 (got '{text}')", location=where) from None
    if every < 1:
        raise ScenarioError(f"must be at least 1 (got {every})", location=where)
    return every


class Layout(enum.StrEnum):
    """How ``run`` draws its tables (``--format``)."""

    table = "table"
    markdown = "markdown"


FormatOpt = Annotated[
    Layout | None,
    typer.Option("--format", help="table (default) or markdown: the tables as Markdown, for a file or a report.",
                 show_default=False),
]


def run(
    scenario: ScenarioArg,
    seed: SeedOpt = None,
    runs: RunsOpt = 1,
    steps: StepsOpt = None,
    overrides: SetOpt = None,
    executor: ExecutorOpt = Executor.batched,
    as_json: JsonOpt = False,
    series: SeriesOpt = None,
    every_text: SeriesEveryOpt = None,
    layout: FormatOpt = None,
    debug: DebugOpt = False,
) -> None:
    """Run worlds of SCENARIO (seeds SEED … SEED+RUNS-1) and summarise each one.

    The table shows, per world: whether and when the food was found, the units returned, the
    return rate, the phase of the robot that found the food, and when the robots switched into
    each phase (first → last step, and the spread). With --json, exactly one JSON document is
    printed on stdout instead; with --format markdown, the tables as Markdown (for a file or a
    report; a table sent to a file or a pipe is never cut to a terminal's width either). With
    --series FILE, the per-step counts of every world (phases,
    roles, carrying, delivered, signals) are written to FILE as well; they change no result.

    A long run shows a progress bar with an ETA on stderr when stderr is a terminal (not with
    --json). Ctrl-C or SIGTERM stops the run: the worlds that had finished are shown (with --json,
    in the usual document marked "interrupted": true) and the exit code is 130.

    Worlds of more than 250 robots run with the C allocator keeping freed memory for the next
    step (fewer page faults, the same results); SWARMBT_KEEP_FREED_MEMORY=0 leaves it alone.

    Example: `swarmbt run scenarios/adaptive.yaml --runs 10 --seed 0 --set world.food.distance=3`
    """
    # The handlers go in first, so that a signal even while the scenario loads ends in a valid
    # report (of no worlds); they stay until the report is written, so it is never cut short. A
    # signal during the last step changes nothing: every world has finished, the report is whole.
    every = series_every(every_text, series)
    recorder = None
    if series is not None:
        from swarmbt.timeseries import SeriesRecorder, check_series_path

        check_series_path(series)
        recorder = SeriesRecorder(every)
    with stop_on_signals() as stop:
        loaded = load(scenario, overrides)
        from swarmbt.sim import RunInterrupted, run_scenario

        allocator.for_large_worlds(loaded.model.swarm.robots)

        check_seeds(loaded.model.seed if seed is None else seed, runs, given=seed is not None)
        cap = steps if steps is not None else loaded.model.steps
        show_bar = bars.wanted(as_json=as_json) and runs * cap >= LONG_RUN
        interrupted: RunInterrupted | None = None
        with _progress(enabled=show_bar, runs=runs) as progress:
            try:
                report = run_scenario(
                    loaded, seed=seed, runs=runs, steps=steps, executor=executor.value, progress=progress,
                    every=bars.EVERY, stop=stop, attach=None if recorder is None else recorder.attach,
                )
            except RunInterrupted as exc:
                interrupted = exc
                report = RunReport(scenario=loaded.model.name, runs=exc.results, executor=executor.value,
                                   identity=loaded.identity())
        _show(loaded, report, as_json=as_json, interrupted=interrupted is not None,
              layout=layout or Layout.table)
        if recorder is not None and series is not None and interrupted is None:
            written = recorder.write(series)
            # as report's exports do: beside the tables, or on stderr when stdout is one JSON document
            console = output.err() if as_json else output.out()
            console.print(Text(f"wrote {written} series rows to {series}"), soft_wrap=True)
        if interrupted is not None:
            cause = f" by {stop.name}" if stop.name else ""
            done = len(interrupted.results)
            output.err().print(
                Text(f"interrupted{cause}: {done} of {interrupted.requested} worlds had finished"
                     f"{' and are shown' if done else ''}"),
                soft_wrap=True,
            )
            raise typer.Exit(EXIT_INTERRUPTED)


def _show(loaded: LoadedScenario, report: RunReport, *, as_json: bool, interrupted: bool,
          layout: Layout = Layout.table) -> None:
    """The report on stdout: one JSON document, or the tables (none for a run with no world)."""
    if as_json:
        document = report.to_json()
        if interrupted:
            document["interrupted"] = True
        output.print_json(document)
        return
    if not report.runs:
        return
    console = output.out()
    table = runs_table(loaded, report)
    summary = report.to_json().get("summary", {})
    if layout is Layout.markdown:
        output.print_text(table.markdown() + "\n\n" + totals_markdown(summary))
        return
    for renderable in (table.rich(), totals_table(summary)):
        if not console.is_terminal:  # a file or a pipe gets the whole table, however wide
            natural = Measurement.get(console, console.options.update(width=10_000), renderable).maximum
            console = output.out(width=max(console.width, natural))
        console.print(renderable)


@contextmanager
def _progress(*, enabled: bool, runs: int) -> Iterator[BatchProgress | None]:
    """A transient bar of simulated steps over every batch, or nothing when not ``enabled``."""
    from swarmbt.sim import MAX_BATCH

    with bars.bar("simulating", "steps", enabled=enabled) as shown:
        if shown is None:
            yield None
            return
        yield BatchProgress(math.ceil(runs / MAX_BATCH), lambda done, total: shown.update(done, total))


def _cell(value: Any, fmt: str = "{}") -> str:
    if value is None:
        return "—"
    if isinstance(value, bool):
        return "yes" if value else "no"
    return fmt.format(value)


def _switch_cell(stats: dict[str, Any] | None) -> str:
    if not stats or stats.get("first") is None:
        return "—"
    first, last, spread = stats.get("first"), stats.get("last"), stats.get("spread")
    return f"{first}→{_cell(last)} ({_cell(spread)})"


@dataclass(frozen=True)
class RunsTable:
    """The run table's contents, apart from how it is drawn: a title, the headers (with how each
    column is aligned), one row of text per world, and a caption for what needs saying."""

    title: str
    headers: list[tuple[str, str]]
    rows: list[list[str]]
    caption: str | None

    def rich(self) -> Table:
        """For a terminal: no cell is cut short; a header may wrap onto two lines instead."""
        table = Table(title=self.title, caption=self.caption, box=box.SIMPLE_HEAD)
        for header, justify in self.headers:
            # no cell wraps (a step split over two lines reads as two); only the fault list may
            table.add_column(header, justify=justify, overflow="fold",  # type: ignore[arg-type]
                             no_wrap=header != "robots struck")
        for row in self.rows:
            table.add_row(*row)
        return table

    def markdown(self) -> str:
        """A GitHub Markdown table, for a file or a pipe: one line per world, never wrapped."""
        align = {"right": "---:", "center": ":---:", "left": "---"}
        lines = [f"**{self.title}**", "", "| " + " | ".join(h for h, _ in self.headers) + " |",
                 "|" + "|".join(align[j] for _, j in self.headers) + "|"]
        lines += ["| " + " | ".join(cell.replace("|", "\\|") for cell in row) + " |" for row in self.rows]
        if self.caption:
            lines += ["", *(f"{line}  " for line in self.caption.splitlines())]
        return "\n".join(lines)


def runs_table(loaded: LoadedScenario, report: Any) -> RunsTable:
    """One row per world: seed, when food was found, returned, return rate, the finding robot's
    phase, when robots switched into each phase, and (where it applies) switches back into the
    initial phase, phase changes per robot, and robots struck by faults."""
    initial = loaded.model.phases.initial
    phases = [p for p in loaded.model.phases.phases if p != initial]
    title = f"{report.scenario}: {len(report.runs)} world{'s' if len(report.runs) != 1 else ''}"
    headers = [("seed", "right"), ("found", "right"), ("returned", "right"), ("rate", "right"),
               ("in phase", "left")]
    headers += [(f"→ {phase}", "right") for phase in phases]
    # a colony that switches back into its initial phase: when, and how often robots changed phase
    back = any(s.get("to") == initial for r in report.runs for s in r.switches)
    if back:
        headers += [(f"→ {initial} (back)", "right"), ("phase changes max / mean", "right")]
    faulty = bool(loaded.model.faults)
    if faulty:
        headers.append(("robots struck", "left"))
    rows = []
    for r in report.runs:
        rows.append([
            str(r.seed),
            _cell(r.time_found) if r.found else "no",
            _cell(r.returned),
            _cell(r.return_rate, "{:.4f}"),
            _cell(r.found_in_phase),
            *(_switch_cell(r.phases.get(p)) for p in phases),
            *([_back_cell(r.switches, initial), _changes_cell(r.phase_changes)] if back else []),
            *([_struck_cell(r.faults)] if faulty else []),
        ])
    notes = []
    if phases:
        notes.append("→ phase: first→last step a robot switched in (spread)")
    if back:
        notes.append(f"(back): switches into {initial}, first→last (occurrences)")
    return RunsTable(title, headers, rows, "\n".join(notes) or None)


def summary_table(loaded: LoadedScenario, report: Any) -> Table:
    """The run table as a rich table (:func:`runs_table`)."""
    return runs_table(loaded, report).rich()


def _back_cell(switches: list[dict[str, Any]], initial: str) -> str:
    """``120 → 340 (2×)``: the first and the last step a robot switched back into ``initial``, and
    how many occurrences of such switches there were."""
    into = [s for s in switches if s.get("to") == initial]
    if not into:
        return "—"
    first = min(int(s["first"]) for s in into)
    last = max(int(s["last"]) for s in into)
    return f"{first}→{last} ({len(into)}×)"


def _changes_cell(changes: dict[str, Any]) -> str:
    return f"{changes.get('max', 0)} / {float(changes.get('mean', 0.0)):.2f}"


def _struck_cell(faults: list[dict[str, Any]]) -> str:
    """``motor 2, complete 1``: how many robots each fault mode struck in one world."""
    from swarmbt.world.faults import failed_by_mode

    counts = failed_by_mode(faults)
    return ", ".join(f"{mode} {n}" for mode, n in counts.items()) or "none"


def _summary_value(value: Any) -> str:
    if isinstance(value, float):
        return f"{value:.4g}"
    if isinstance(value, dict):
        return ", ".join(f"{k}: {v}" for k, v in value.items()) or "—"
    return _cell(value)


def totals_markdown(summary: dict[str, Any]) -> str:
    """The summary as a two-column Markdown table."""
    lines = ["| summary | |", "|---|---:|"]
    lines += [f"| {key.replace('_', ' ')} | {_summary_value(value)} |" for key, value in summary.items()]
    return "\n".join(lines)


def totals_table(summary: dict[str, Any]) -> Table:
    """The report's summary (success rate, means and spreads) as a two-column table."""
    table = Table(title="summary", show_header=False)
    table.add_column("key")
    table.add_column("value", justify="right")
    for key, value in summary.items():
        table.add_row(key.replace("_", " "), _summary_value(value))
    return table
