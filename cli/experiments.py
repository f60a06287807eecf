"""Experiment commands: ``sweep`` (grid × seeds into a results database), ``report``, ``reproduce``.

Each command is a thin layer over :mod:`swarmbt.experiments`: it builds the executor the options
ask for, shows the library's progress reports as a rich progress bar with an ETA on stderr (on a
terminal, and not under ``--json``; otherwise a plain line every half minute), and prints tables
(or one JSON document) at the end, with one "ran on" line per distinct provenance of the runs. An
interrupted sweep (Ctrl-C, or SIGTERM from a batch system) keeps every committed run and exits with
130 after saying how to resume.

The ETA comes from the sweep's *work* (unit steps weighted by cost, :class:`SweepProgress`), not
from its runs: a pooled unit's quick worlds finish early and its slow ones together at its end, so
runs arrive in bursts while the work advances steadily.
"""

from __future__ import annotations

import json
import math
import signal
import time
from collections.abc import Iterator, Mapping
from contextlib import contextmanager
from pathlib import Path
from types import FrameType
from typing import Annotated, Any

import typer
from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn
from rich.table import Table
from rich.text import Text

from swarmbt.experiments.executors import SweepExecutor
from swarmbt.experiments.regions import Boundary
from swarmbt.experiments.report import (
    DISTANCE_KEY,
    LOOSE_SYNC_STEPS,
    NEAR_LIMIT,
    SYNC_STEPS,
    Report,
    Series,
    Stats,
    SwitchSynchrony,
)
from swarmbt.experiments.reproduce import Comparison
from swarmbt.experiments.runner import ScenarioCount, SweepInterrupted, SweepOutcome, SweepProgress
from swarmbt.experiments.sweepfile import SeriesSpec, Sweep
from swarmbt.experiments.work import DEFAULT_CHUNK
from swarmbt.provenance import describe
from swarmbt.sim import MAX_BATCH

from . import output
from .options import RUNS, STEPS, DebugOpt, FlagError, JsonOpt, Limit, checked

EXIT_INTERRUPTED = 130
"""Exit code of a sweep stopped by Ctrl-C or SIGTERM (128 + SIGINT, as shells report it)."""

SweepArg = Annotated[
    Path, typer.Argument(help="Sweep YAML file.", show_default=False, metavar="SWEEP.yaml")
]
DbArg = Annotated[
    Path,
    typer.Argument(help="Results database (SQLite), or a runs file (.csv, .csv.gz) that report --csv wrote.",
                   show_default=False, metavar="DB"),
]
DbOpt = Annotated[
    Path | None,
    typer.Option(
        "--db", help="Results database (default: ./results/NAME.sqlite, NAME the sweep's name).",
        show_default=False
    ),
]
WORKERS = Limit(ge=1, source="a worker count")
SERIES_EVERY = Limit.of(SeriesSpec, "every", "the sweep key 'series.every'")
CHUNK = Limit(ge=1, le=MAX_BATCH, source="the simulation's largest batch")
WorkersOpt = Annotated[
    int | None,
    typer.Option(
        "--workers",
        "-w",
        help="Worker processes (default: all cores). 1 runs in this process; with --dask local, the "
        "cluster's worker count.",
        callback=checked(WORKERS),
        show_default=False,
    ),
]
DaskOpt = Annotated[
    str | None,
    typer.Option(
        "--dask",
        help="Run on Dask: a scheduler address (tcp://host:8786) or 'local' for a LocalCluster "
        "(needs the dask extra).",
        metavar="ADDRESS|local",
        show_default=False,
    ),
]
ChunkOpt = Annotated[
    int,
    typer.Option(
        "--chunk",
        help=f"Most worlds per work unit (one batched simulation; worlds of different grid points share "
        f"one where they can), {CHUNK.describe()}.",
        callback=checked(CHUNK),
    ),
]
SeriesEveryOpt = Annotated[
    int | None,
    typer.Option(
        "--series-every",
        help=f"Store every run's time series in the database, every K steps ({SERIES_EVERY.describe()}; "
        "step 0 and each world's last step always), whatever the sweep file's series: says. Runs "
        "already in the database keep what they have.",
        metavar="K",
        callback=checked(SERIES_EVERY),
        show_default=False,
    ),
]
PlotsOpt = Annotated[
    Path | None,
    typer.Option(
        "--plots",
        help="Write Fig. 5's plots (success_rate.png, time_found.png, return_rate.png) into DIR, and the "
        "robustness and scaling studies' figures when the runs hold them (needs the plot extra).",
        metavar="DIR",
        show_default=False,
    ),
]
SeriesPlotOpt = Annotated[
    bool,
    typer.Option(
        "--series",
        help="Also plot the stored time series into the --plots folder: one series-COLUMN.png per column, "
        "a panel per food distance, per algorithm the median over seeds and its 25–75 % band. Exit 2 "
        "if the database holds none.",
    ),
]
SeriesColumnOpt = Annotated[
    list[str] | None,
    typer.Option(
        "--series-column",
        help="A series column to plot (repeatable; default: every phase.NAME, and delivered), e.g. "
        "phase.sweeper, carrying, role.beacon, signal.NAME.",
        metavar="COLUMN",
        show_default=False,
    ),
]
CsvOpt = Annotated[
    Path | None,
    typer.Option("--csv", help="Also export every run to this runs file (CSV; gzip-compressed when FILE ends in "
                 ".gz), which swarmbt report reads back.", metavar="FILE", show_default=False),
]
ParquetOpt = Annotated[
    Path | None,
    typer.Option(
        "--parquet",
        help="Also export every run to this Parquet file (needs the parquet extra).",
        metavar="FILE",
        show_default=False,
    ),
]
NearOpt = Annotated[
    float,
    typer.Option("--near", help="Food distances up to this many metres make up regions r1–r3.", min=0.0),
]
GroupByOpt = Annotated[
    str | None,
    typer.Option(
        "--group-by",
        help="Run the per-distance tables along this grid key instead of the food distance (e.g. "
        "world.food.1.distance for a sweep over worlds with several sources).",
        metavar="KEY",
        show_default=False,
    ),
]
ExperimentArg = Annotated[
    str, typer.Argument(help="The published evaluation to rerun (hoff2010).", metavar="EXPERIMENT")
]
PaperRunsOpt = Annotated[
    int,
    typer.Option(
        "--runs",
        "-n",
        help=f"Runs per data point (seeds 0 … N-1), {RUNS.describe()}; the paper used 100.",
        callback=checked(RUNS),
    ),
]


def _distances(value: str | None) -> list[float] | None:
    """``--distances 1,2.5`` as numbers; whether the grid has them is the sweep's to say."""
    if value is None:
        return None
    out: list[float] = []
    for item in value.split(","):
        text = item.strip()
        try:
            number = float(text)
        except ValueError:
            raise FlagError(
                f"--distances: expected food distances in metres separated by commas (1,2.5), got {value!r}"
            ) from None
        if not math.isfinite(number) or number <= 0:
            raise FlagError(f"--distances: must be positive finite numbers, got {text}")
        out.append(number)
    return out


DistancesOpt = Annotated[
    str | None,
    typer.Option(
        "--distances",
        help="Only these food distances of the grid, in metres, comma-separated (e.g. 1,2.5): a smoke "
        "test. Their runs are the full evaluation's and count towards it.",
        metavar="D1,D2,…",
        show_default=False,
    ),
]
OnlyOpt = Annotated[
    list[str] | None,
    typer.Option(
        "--only",
        help="Only the grid points whose KEY is one of these values, e.g. --only swarm.robots=20,50 "
        "(repeatable, one key each): part of a large sweep now, the rest later. They are the full "
        "sweep's very runs, so a later run of the whole file into the same database skips them.",
        metavar="KEY=V1,V2",
        show_default=False,
    ),
]
ResumeFromOpt = Annotated[
    Path | None,
    typer.Option(
        "--resume-from",
        help="First copy into the database this sweep's runs from FILE (a runs file that report --csv "
        "wrote, or another database), after rerunning the shortest of them to check its digest; then "
        "run only what is missing. Exit 2 if FILE was made by another model version.",
        metavar="FILE",
        show_default=False,
    ),
]


def _only(items: list[str] | None) -> dict[str, list[Any]] | None:
    """``--only KEY=V1,V2`` as ``{KEY: [V1, V2]}``, each value read as a YAML scalar (20, 1.5, true)."""
    if not items:
        return None
    import yaml

    out: dict[str, list[Any]] = {}
    for item in items:
        key, eq, text = item.partition("=")
        key = key.strip()
        if not eq or not key or not text.strip():
            raise FlagError(f"--only: expected KEY=V1,V2 (e.g. swarm.robots=20,50), got {item!r}")
        if key in out:
            raise FlagError(f"--only: key '{key}' is given twice; list its values once: {key}=V1,V2")
        values: list[Any] = []
        for part in text.split(","):
            try:
                value = yaml.safe_load(part.strip())
            except yaml.YAMLError:
                value = part.strip()
            if value is None or isinstance(value, (list, dict)):
                raise FlagError(f"--only: '{part.strip()}' in {item!r} is not one value")
            values.append(value)
        out[key] = values
    return out


CapStepsOpt = Annotated[
    int | None,
    typer.Option(
        "--steps",
        help=f"Cap every world at this many steps, {STEPS.describe()}: a smoke test. Capped runs are "
        "not the evaluation's; they go to their own database (default: ./results/NAME-stepsN.sqlite).",
        callback=checked(STEPS),
        show_default=False,
    ),
]
VariantOpt = Annotated[
    str,
    typer.Option(
        "--variant",
        help="Which model runs the evaluation: shipped, or literal (the paper as written: every "
        "addition switched off, docs/ablation.md).",
        metavar="NAME",
    ),
]


# -- sweep ----------------------------------------------------------------------------------------------


def sweep(
    sweep_file: SweepArg,
    db: DbOpt = None,
    workers: WorkersOpt = None,
    dask: DaskOpt = None,
    chunk: ChunkOpt = DEFAULT_CHUNK,
    series_every: SeriesEveryOpt = None,
    only: OnlyOpt = None,
    resume_from: ResumeFromOpt = None,
    debug: DebugOpt = False,
) -> None:
    """Run every scenario × grid point × seed of SWEEP.yaml into a resumable results database.

    Runs already in the database are skipped, so rerunning a finished sweep does nothing and
    rerunning an interrupted one (Ctrl-C, SIGKILL, a lost node) runs only what is missing. Each
    finished unit of work is committed at once: a kill never loses a committed run. With
    --series-every K (or series: {every: K} in the sweep file) each run's time series is stored
    too; `swarmbt report DB --series --plots DIR` plots them. --only KEY=V1,V2 runs part of the
    grid now (the same runs as the whole sweep's). --resume-from FILE carries a study on from the
    runs file of an earlier machine.

    Example: `swarmbt sweep scenarios/hoff2010-sweep.yaml --workers 2`
    """
    from swarmbt.experiments.runner import default_db_path
    from swarmbt.experiments.sweepfile import load_sweep

    loaded = load_sweep(sweep_file, series_every=series_every, only=_only(only))
    output.warnings(loaded.warnings)
    path = db if db is not None else default_db_path(loaded)
    outcome = _run(loaded, path, workers=workers, dask=dask, chunk=chunk, resume=resume_from)
    console = output.out()
    console.print(_counts_table(loaded.name, outcome.counts))
    console.print(_outcome_line(outcome), soft_wrap=True)
    console.print(Text(f"next: swarmbt report {outcome.db}"), soft_wrap=True)


def _run(
    loaded: Sweep,
    path: Path,
    *,
    workers: int | None,
    dask: str | None,
    chunk: int,
    as_json: bool = False,
    resume: Path | None = None,
) -> SweepOutcome:
    """Open the database, run the sweep with a progress display; exit 130 when interrupted."""
    from swarmbt.experiments.executors import make_executor
    from swarmbt.experiments.runner import run_sweep
    from swarmbt.experiments.store import ResultsStore

    executor = make_executor(workers=workers, dask=dask)
    with ResultsStore.open(path, create=True) as store:
        if resume is not None:
            from swarmbt.experiments.resume import resume_from

            copied = resume_from(store, resume, loaded)
            if not as_json:
                output.out().print(Text(copied.describe(resume)), soft_wrap=True)
        with _progress(loaded, executor, bar=not as_json) as progress:
            try:
                with _sigterm_as_interrupt():
                    outcome = run_sweep(loaded, store, executor, chunk=chunk, progress=progress)
            except SweepInterrupted as stop:
                progress.close()
                output.error(str(stop))
                raise typer.Exit(EXIT_INTERRUPTED) from None
    versions = outcome.versions
    if len(versions) > 1:
        output.warnings(
            [f"{outcome.db} holds runs of several swarmbt versions ({', '.join(versions)}); runs are "
             "skipped by scenario hash and seed, whatever version made them"]
        )
    return outcome


@contextmanager
def _sigterm_as_interrupt() -> Iterator[None]:
    """Treat SIGTERM (a batch system's "time is up") like Ctrl-C while a sweep runs."""

    def handler(signum: int, frame: FrameType | None) -> None:
        raise KeyboardInterrupt

    try:
        previous = signal.signal(signal.SIGTERM, handler)
    except ValueError:  # not the main thread: leave signals alone
        yield
        return
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, previous)


class _Display:
    """The progress callback: a rich bar with an ETA on a terminal, a plain line every half minute
    otherwise (a log file, a batch system's output, or a command printing ``--json``)."""

    LOG_EVERY = 30.0
    SCALE = 10_000  # the bar's length in steps: the work done, as a share

    def __init__(self, sweep: Sweep, executor: SweepExecutor, *, bar: bool = True) -> None:
        self.sweep = sweep
        self.executor = executor
        self.console = output.err()
        self.want_bar = bar
        self.bar: Progress | None = None
        self.task: Any = None
        self.last_log = 0.0
        self.started = False

    def open(self) -> None:
        if self.want_bar and self.console.is_terminal:
            self.bar = Progress(
                TextColumn("[bold]{task.description}"),
                BarColumn(),
                TextColumn("{task.fields[runs]} runs"),
                TimeElapsedColumn(),
                TextColumn("eta {task.fields[eta]}"),
                TextColumn("{task.fields[found]}"),
                console=self.console,
                transient=True,
            )
            self.bar.start()

    def close(self) -> None:
        if self.bar is not None:
            self.bar.stop()
            self.bar = None

    def __call__(self, p: SweepProgress) -> None:
        found = _found_text(p.counts)
        if not self.started:
            self.started = True
            resumed = f", {p.skipped} already in the database" if p.skipped else ""
            self.console.print(
                Text(f"sweep {p.sweep}: {p.total} runs{resumed}; running {self.executor.describe()}"), soft_wrap=True
            )
        runs = f"{p.completed}/{p.total}"
        eta = _clock(p.eta)
        if self.bar is not None:
            done = round(self.SCALE * p.fraction)
            if self.task is None:
                self.task = self.bar.add_task(
                    p.sweep, total=self.SCALE, completed=done, runs=runs, eta=eta, found=found
                )
            else:
                self.bar.update(self.task, completed=done, runs=runs, eta=eta, found=found)
            return
        now = time.monotonic()
        if p.done and (now - self.last_log >= self.LOG_EVERY or p.completed == p.total):
            self.last_log = now
            self.console.print(
                Text(f"{p.sweep}: {runs} runs, {100.0 * p.fraction:.0f}% of the work, {p.elapsed:.0f} s, "
                     f"eta {eta}; {found}"),
                soft_wrap=True,
            )


def _clock(seconds: float | None) -> str:
    """``1:02:03`` (hours, minutes, seconds), ``-:--:--`` when not known yet."""
    if seconds is None or not math.isfinite(seconds):
        return "-:--:--"
    total = max(0, round(seconds))
    return f"{total // 3600}:{total % 3600 // 60:02d}:{total % 60:02d}"


@contextmanager
def _progress(sweep: Sweep, executor: SweepExecutor, *, bar: bool = True) -> Iterator[_Display]:
    display = _Display(sweep, executor, bar=bar)
    display.open()
    try:
        yield display
    finally:
        display.close()


def _found_text(counts: Mapping[str, ScenarioCount]) -> str:
    return " · ".join(f"{name} {c.found}/{c.runs} found" for name, c in counts.items())


def _counts_table(name: str, counts: Mapping[str, ScenarioCount]) -> Table:
    table = Table(title=f"sweep {name}")
    table.add_column("scenario")
    for header in ("runs", "of", "found", "success"):
        table.add_column(header, justify="right")
    for scenario, c in counts.items():
        table.add_row(scenario, str(c.runs), str(c.total), str(c.found), _pct(c.success_rate))
    return table


def _outcome_line(o: SweepOutcome) -> Text:
    parts = [f"{o.done} new run{'s' if o.done != 1 else ''}"]
    if o.skipped:
        parts.append(f"{o.skipped} already in the database")
    parts.append(f"{o.elapsed:.1f} s {o.executor}")
    if o.done and o.worker_seconds:
        parts.append(f"{o.worker_seconds:.1f} worker-seconds")
    return Text(f"{'; '.join(parts)}; results in {o.db}")


# -- report ---------------------------------------------------------------------------------------------


def report(
    db: DbArg,
    as_json: JsonOpt = False,
    plots: PlotsOpt = None,
    series: SeriesPlotOpt = False,
    series_column: SeriesColumnOpt = None,
    csv: CsvOpt = None,
    parquet: ParquetOpt = None,
    near: NearOpt = NEAR_LIMIT,
    group_by: GroupByOpt = None,
    debug: DebugOpt = False,
) -> None:
    """The paper-style table and Fig. 5 from a results database, and the stored time series.

    Per algorithm (scenario): success rate and time food found (mean ± sd) for the food in r1–r3
    (distance ≤ --near) and anywhere; then, per food distance, success rate, time found and return
    rate; then, per algorithm that switches, how synchronously each colony switch spread through
    the swarm; and when the runs vary swarm.robots, each algorithm's region boundary (where success
    falls below 50 %, with its 95 % interval) at each swarm size. --plots DIR writes the three figures
    of Fig. 5 as PNG files (and region_boundaries.png for the swarm sizes); --json prints the numbers
    as one JSON document instead of tables. --series (with --plots DIR) also plots the time series a
    sweep stored (series: {every: K}), one figure per --series-column. Runs with several food
    sources, or finite ones, add a table of results per source; --group-by KEY runs the
    per-distance tables along another grid key.

    Example: `swarmbt report results/hoff2010.sqlite --plots docs/img/hoff2010`
    """
    from swarmbt.experiments.report import load_report

    if series and plots is None:
        raise FlagError("--series: the figures go into the --plots folder: add --plots DIR")
    if series_column and not series:
        raise FlagError("--series-column: is only meaningful with --series")
    result = load_report(db, near_limit=near, group_by=group_by)
    stored = _series_summary(db)
    columns: list[str] = []
    if series:
        from swarmbt.experiments.seriesplot import choose_series_columns

        # checked before anything is written: no, or unknown, series is bad input (exit 2)
        columns = choose_series_columns(db, stored["columns"], series_column)
    _exports(db, csv=csv, parquet=parquet, quiet=as_json)
    from swarmbt.experiments.ablation import ablation_of

    from .ablation import ablation_table

    ablation = ablation_of(db, result)
    written = _plots(result, plots)
    if plots is not None and any(r.effect is not None for r in ablation):
        from swarmbt.experiments.ablation_figures import write_ablation_figure

        written.append(write_ablation_figure(ablation, plots))
    if plots is not None:
        written += _sensitivity_plots(db, plots)
    if series and plots is not None:
        from swarmbt.experiments.seriesplot import write_series_figures

        written += write_series_figures(db, plots, columns)
    if as_json:
        doc = result.to_json()
        doc["series"] = stored
        doc["ablation"] = [r.to_json() for r in ablation]
        doc["plots"] = [str(p) for p in written]
        output.print_json(doc)
        return
    print_report(result)
    if ablation:
        output.out().print(ablation_table(ablation))
    if stored["runs"]:
        strides = ", ".join(str(k) for k in stored["every"])
        hint = "" if series else "; plot them with --series --plots DIR"
        output.out().print(
            Text(f"time series: stored for {stored['runs']} of {result.runs} runs (every {strides} steps){hint}"),
            soft_wrap=True,
        )
    for p in written:
        output.out().print(Text(f"wrote {p}"), soft_wrap=True)


def _series_summary(db: Path) -> dict[str, Any]:
    """How many runs have a stored series, with which strides and columns (``report --json``'s ``series``)."""
    from swarmbt.experiments.store import ResultsStore

    with ResultsStore.open(db) as store:
        runs = store.series_count()
        every = store.series_strides()
        columns = [c for c in store.series_columns() if c != "step"]
    return {"runs": runs, "every": every, "columns": columns}


def _exports(db: Path, *, csv: Path | None, parquet: Path | None, quiet: bool) -> None:
    if csv is None and parquet is None:
        return
    from swarmbt.experiments.store import ResultsStore

    console = output.err() if quiet else output.out()
    with ResultsStore.open(db) as store:
        if csv is not None:
            n = store.export_csv(csv)
            console.print(Text(f"wrote {n} runs to {csv}"), soft_wrap=True)
        if parquet is not None:
            n = store.export_parquet(parquet)
            console.print(Text(f"wrote {n} runs to {parquet}"), soft_wrap=True)


def _plots(result: Report, folder: Path | None) -> list[Path]:
    if folder is None:
        return []
    from swarmbt.experiments.figures import write_figures

    return write_figures(result, folder)


def _sensitivity_plots(db: Path, folder: Path) -> list[Path]:
    """The sensitivity study's figures the database's runs hold (docs/sensitivity.md); none for others."""
    from swarmbt.experiments.sensitivity_figures import write_sensitivity_figures
    from swarmbt.experiments.store import ResultsStore

    with ResultsStore.open(db) as store:
        rows = list(store.iter_rows())
    return write_sensitivity_figures(rows, folder)


def print_report(result: Report) -> None:
    """The overall table, one table per algorithm by food distance, the reach, switch synchrony."""
    console = output.out()
    if not result.series:
        console.print(Text(f"{result.source}: no runs yet"))
        return
    console.print(overall_table(result))
    for series in result.series:
        console.print(distance_table(series, result.x_axis))
    reach = [
        f"{s.label} ≥ {result.threshold:.0%} up to {_metres(s.reach)}" for s in result.series
    ]
    console.print(Text("reach (largest distance with success ≥ threshold): " + "; ".join(reach)),
                  soft_wrap=True)
    for s in result.series:
        if s.boundary is not None:
            console.print(Text(f"{s.label}: success falls below one half {boundary_phrase(s.boundary)}"),
                          soft_wrap=True)
    print_switches(result)
    if result.sources:
        console.print(sources_table(result))
    if result.robustness:
        console.print(robustness_table(result))
    if result.scaling:
        console.print(scaling_table(result))
    for line in provenance_lines(result):
        console.print(line, soft_wrap=True)


_NOT_COMPARED = frozenset({"fingerprint", "runs", "sweeps"})


def provenance_lines(result: Report) -> list[Text]:
    """One "ran on" line per distinct provenance, and a plain warning when the runs have several."""
    envs = result.environments
    lines = [
        Text(f"ran on: {describe(env)} ({env['runs']} run{'s' if env['runs'] != 1 else ''})")
        for env in envs
    ]
    unrecorded = result.unrecorded or 0
    if unrecorded:
        from swarmbt.experiments.runs_file import is_runs_file

        why = ("a runs file keeps no provenance: the database it was exported from does"
               if result.source and is_runs_file(result.source) else "made before swarmbt recorded provenance")
        lines.append(Text(f"ran on: not recorded for {unrecorded} run{'s' if unrecorded != 1 else ''} ({why})"))
    if len(envs) > 1:
        keys = [k for k in dict.fromkeys(k for env in envs for k in env) if k not in _NOT_COMPARED]
        differ = [k for k in keys if len({json.dumps(env.get(k), sort_keys=True) for env in envs}) > 1]
        lines.append(
            Text.assemble(
                ("warning: ", "bold yellow"),
                f"these runs were computed in {len(envs)} different environments (they differ in "
                f"{', '.join(differ)}); results may differ between machines, so compare them per "
                "environment before pooling them",
            )
        )
    return lines


def overall_table(result: Report) -> Table:
    table = Table(
        title=f"{result.runs} runs" + (f" of {', '.join(result.sweeps)}" if result.sweeps else ""),
        caption=f"r1–r3: food at most {result.near_limit:g} m from the nest; time found: mean ± sd "
        "steps over the runs that found it",
    )
    table.add_column("algorithm")
    table.add_column("r1–r3\nsuccess", justify="right")
    table.add_column("r1–r3\ntime found", justify="right")
    table.add_column("whole range\nsuccess", justify="right")
    table.add_column("whole range\ntime found", justify="right")
    table.add_column("runs", justify="right")
    for s in result.series:
        table.add_row(
            s.label,
            _pct(s.near.success_rate),
            _pm(s.near.time_found_mean, s.near.time_found_sd),
            _pct(s.whole.success_rate),
            _pm(s.whole.time_found_mean, s.whole.time_found_sd),
            str(s.whole.runs),
        )
    return table


def sources_table(result: Report) -> Table:
    """Per algorithm and food source: found, when, units returned, and (finite sources) emptied."""
    table = Table(title="results per food source",
                  caption="found: runs in which a robot touched the source, and the mean step it first did; "
                  "returned: mean units home from it per run; emptied: runs that left it with no units")
    for header in ("algorithm", "source", "runs", "found", "found at", "returned", "emptied"):
        table.add_column(header, justify="left" if header == "algorithm" else "right")
    for p in result.sources:
        table.add_row(p.label, str(p.source), str(p.runs), str(p.found),
                      "–" if p.found_mean is None else f"{p.found_mean:.0f}", f"{p.returned_mean:.3g}",
                      "endless" if p.emptied is None else str(p.emptied))
    return table


def distance_table(series: Series, axis: str = DISTANCE_KEY) -> Table:
    by = "food distance" if axis == DISTANCE_KEY else axis
    table = Table(title=f"{series.label} by {by}")
    for header, justify in (
        ("distance (m)" if axis == DISTANCE_KEY else axis, "right"),
        ("runs", "right"),
        ("success", "right"),
        ("time found", "right"),
        ("return rate (/step)", "right"),
        ("found in phase", "left"),
    ):
        table.add_column(header, justify=justify)  # type: ignore[arg-type]
    for d, st in series.by_distance:
        table.add_row(
            f"{d:g}",
            str(st.runs),
            _pct(st.success_rate),
            _pm(st.time_found_mean, st.time_found_sd),
            _pm(st.return_rate_mean, st.return_rate_sd, "{:.3g}"),
            _phases(st),
        )
    return table


def robustness_table(result: Report) -> Table:
    """The robustness study: each algorithm under each fault mode, by failed fraction (distances pooled)."""
    table = Table(
        title="robustness: success, time found and switch synchrony against the failed fraction",
        caption="failed: the share of robots struck at the fault's step (message loss: of messages lost); "
        "0 % is the fault-free run; food distances pooled; struck: robots the faults struck per run; "
        "spread: median steps from the first to the last robot taking the first colony switch",
    )
    for header, justify in (
        ("algorithm", "left"), ("mode", "left"), ("robots", "right"), ("failed", "right"), ("runs", "right"),
        ("success", "right"), ("time found", "right"), ("switched", "right"), ("spread", "right"),
        ("struck", "right"),
    ):
        table.add_column(header, justify=justify)  # type: ignore[arg-type]
    last: tuple[str, str, int | None] | None = None
    for p in result.robustness:
        here = (p.scenario, p.mode, p.robots)
        if last is not None and here[:2] != last[:2]:
            table.add_section()
        table.add_row(
            p.scenario if last is None or here[0] != last[0] else "",
            p.mode.replace("_", " "),
            "own" if p.robots is None else str(p.robots),
            f"{100 * p.fraction:g} %",
            str(p.runs),
            _pct(p.success_rate),
            _pm(p.time_found_mean, p.time_found_sd),
            str(p.switched),
            "—" if p.spread_median is None else f"{p.spread_median:g}",
            "—" if p.struck_mean is None else f"{p.struck_mean:.3g}",
        )
        last = here
    return table


def scaling_table(result: Report) -> Table:
    """The scaling study: each algorithm's region boundary at each swarm size."""
    table = Table(
        title="scaling: region boundary against swarm size",
        caption=f"boundary: the food distance at which success falls below {100 * result.threshold:g} %, "
        "interpolated between grid distances; interval: 95 % bootstrap; distances: the size's grid",
    )
    for header, justify in (
        ("algorithm", "left"), ("robots", "right"), ("boundary", "right"), ("95 % interval", "right"),
        ("distances", "right"), ("basis", "left"),
    ):
        table.add_column(header, justify=justify)  # type: ignore[arg-type]
    last: str | None = None
    for p in result.scaling:
        if last is not None and p.scenario != last:
            table.add_section()
        b = p.boundary
        table.add_row(
            p.scenario if p.scenario != last else "",
            f"{p.robots:,}",
            _boundary_end(b.estimate),
            _boundary_end(b.low) if b.low == b.high else f"{_boundary_end(b.low)} to {_boundary_end(b.high)}",
            f"{len(p.distances)}: {p.distances[0]:g}–{p.distances[-1]:g} m",
            basis_word(b),
        )
        last = p.scenario
    return table


def _boundary_end(x: float) -> str:
    if x == float("inf"):
        return "beyond the grid"
    if x == float("-inf"):
        return "before the grid"
    return f"{x:.2f} m"


def repeats_table(result: Report) -> Table | None:
    """Switches some world took more than once (every occurrence counted), or ``None`` if none was."""
    if not any(r.repeated for r in result.repeats):
        return None
    table = Table(title="switches taken more than once", caption="repeated: worlds that took the switch again "
                  "after switching back; most: occurrences in one world; phase changes: of one robot, most / mean")
    for header, justify in (("algorithm", "left"), ("switch", "left"), ("worlds", "right"), ("repeated", "right"),
                            ("most", "right"), ("phase changes", "right")):
        table.add_column(header, justify=justify)  # type: ignore[arg-type]
    for r in result.repeats:
        mean = "—" if r.phase_changes_mean is None else f"{r.phase_changes_mean:.2f}"
        table.add_row(r.scenario, f"{r.source} → {r.target}", str(r.worlds), str(r.repeated), str(r.most),
                      f"{'—' if r.phase_changes_max is None else r.phase_changes_max} / {mean}")
    return table


def print_switches(result: Report) -> None:
    """One switch synchrony table per algorithm that switches, how many runs have none recorded,
    and the switches some world took more than once."""
    console = output.out()
    for table in switch_tables(result):
        console.print(table)
    unrecorded = result.switches_unrecorded
    if unrecorded:
        console.print(
            Text(f"switch synchrony: not recorded for {unrecorded} run{'s' if unrecorded != 1 else ''} (made "
                 "before swarmbt recorded switches)"),
            soft_wrap=True,
        )
    repeats = repeats_table(result)
    if repeats is not None:
        console.print(repeats)


def switch_tables(result: Report) -> list[Table]:
    """Per algorithm with switches: each switch's synchrony by food distance, then over all distances."""
    by_scenario: dict[str, list[SwitchSynchrony]] = {}
    for entry in result.switches:
        by_scenario.setdefault(entry.scenario, []).append(entry)
    return [_switch_table(scenario, entries) for scenario, entries in by_scenario.items()]


def _switch_table(scenario: str, entries: list[SwitchSynchrony]) -> Table:
    table = Table(
        title=f"{scenario}: switch synchrony",
        caption="worlds: runs that took the switch, of the runs with switches recorded; spread: steps from "
        "the first to the last robot taking it (95th percentile: nearest rank); contact latency: per world, "
        "the most steps a robot took from its first radio path to a switched robot to its own switch, "
        "median / 95th percentile over the worlds; never contacted: worlds with robots no such path ever "
        f"reached (in brackets: of those slower than {SYNC_STEPS} steps; docs/synchrony.md); ≤ {SYNC_STEPS} or "
        f"unreached: the share of those worlds that switched within {SYNC_STEPS} steps or were slower with such "
        "robots; left behind: worlds ending with robots still in the old phase; split network: worlds whose "
        "radio network was in several parts at the step the first robot switched (in brackets: of the slower ones)",
    )
    for header, justify in (
        ("switch", "left"),
        ("distance (m)", "right"),
        ("worlds", "right"),
        ("of", "right"),
        ("median spread", "right"),
        ("95th pct spread", "right"),
        (f"spread ≤ {SYNC_STEPS}", "right"),
        (f"spread ≤ {LOOSE_SYNC_STEPS}", "right"),
        ("contact latency", "right"),
        ("never contacted", "right"),
        (f"≤ {SYNC_STEPS} or unreached", "right"),
        ("left behind", "right"),
        ("split network", "right"),
    ):
        table.add_column(header, justify=justify, no_wrap=header == "switch")  # type: ignore[arg-type]
    kind: tuple[str, str] | None = None
    for e in entries:
        label = ""
        if (e.source, e.target) != kind:
            if kind is not None:
                table.add_section()
            kind = (e.source, e.target)
            label = f"{e.source} → {e.target}"
        table.add_row(
            label,
            "all" if e.food_distance is None else f"{e.food_distance:g}",
            str(e.worlds),
            str(e.recorded),
            "—" if e.median_spread is None else f"{e.median_spread:g}",
            "—" if e.p95_spread is None else str(e.p95_spread),
            _pct(e.share_within),
            _pct(e.share_within_loose),
            _latency(e),
            f"{e.unreached_worlds} ({e.late_unreached_worlds})" if e.contact_worlds else "—",
            _pct(e.share_unreached),
            str(e.left_behind_worlds),
            f"{e.split_worlds} ({e.late_split_worlds})",
            style="bold" if e.food_distance is None else None,
        )
    return table


def _latency(e: SwitchSynchrony) -> str:
    """``median / p95`` of the worlds' contact latencies ("—" where none was measured)."""
    if e.median_latency is None or e.p95_latency is None:
        return "—"
    return f"{e.median_latency:g} / {e.p95_latency}"


def _phases(st: Stats) -> str:
    return ", ".join(f"{k} {v}" for k, v in st.found_in_phase.items()) or "—"


def _pct(x: float | None) -> str:
    return "—" if x is None else f"{100 * x:.0f}%"


def _pm(mean: float | None, sd: float | None, fmt: str = "{:.0f}") -> str:
    if mean is None:
        return "—"
    return f"{fmt.format(mean)} ± {fmt.format(sd or 0.0)}"


def _metres(x: float | None) -> str:
    return "—" if x is None else f"{x:g} m"


# -- reproduce ------------------------------------------------------------------------------------------


def reproduce(
    name: ExperimentArg,
    runs: PaperRunsOpt = 100,
    db: DbOpt = None,
    workers: WorkersOpt = None,
    dask: DaskOpt = None,
    chunk: ChunkOpt = DEFAULT_CHUNK,
    distances: DistancesOpt = None,
    steps: CapStepsOpt = None,
    plots: PlotsOpt = None,
    as_json: JsonOpt = False,
    debug: DebugOpt = False,
    variant: VariantOpt = "shipped",
) -> None:
    """Rerun a published evaluation and print our numbers beside the paper's.

    hoff2010 runs the shipped sweep (gradient, sweeper and adaptive × food distance 1–4.75 m in
    0.25 m steps × RUNS seeds) into a resumable database, then prints the paper's table beside ours,
    the region boundaries our runs show (r2: gradient still succeeds in half its runs; r3: sweeper
    does), the phase in which the adaptive swarm found the food at each distance, and how
    synchronously the adaptive swarm's switches spread through it.

    A smoke test: `--runs 2 --distances 1,3 --steps 500` runs a few short worlds through the whole
    pipeline in seconds. `--variant literal` runs the paper as written instead (scenarios/literal/:
    every addition to the paper switched off, docs/ablation.md), into a database of its own.

    Example: `swarmbt reproduce hoff2010 --runs 100 --workers 2 --plots docs/img/hoff2010`
    """
    from swarmbt.experiments.report import load_report
    from swarmbt.experiments.reproduce import compare, experiment, experiment_sweep, placement_edge
    from swarmbt.experiments.runner import default_db_path

    exp = experiment(name, variant)
    loaded = experiment_sweep(exp, runs=runs, distances=_distances(distances), steps=steps)
    output.warnings(loaded.warnings)
    if db is not None:
        path = db
    else:
        path = default_db_path(loaded)
        if steps is not None:  # capped runs are other cells: keep them out of the evaluation's database
            path = path.with_name(f"{loaded.name}-steps{steps}.sqlite")
    outcome = _run(loaded, path, workers=workers, dask=dask, chunk=chunk, as_json=as_json)
    result = load_report(path, keys=loaded.keys(), edge=placement_edge(loaded), whole_limit=exp.whole_limit)
    comparison = compare(exp, result)
    written = _plots(result, plots)
    if as_json:
        doc = comparison.to_json()
        doc["sweep"] = outcome.to_json()
        doc["plots"] = [str(p) for p in written]
        output.print_json(doc)
        return
    console = output.out()
    console.print(Text(exp.title, style="bold"), soft_wrap=True)
    console.print(_outcome_line(outcome), soft_wrap=True)
    console.print(comparison_table(comparison))
    console.print(boundaries_text(comparison), soft_wrap=True)
    if comparison.adaptive:
        console.print(adaptive_table(comparison))
    for series in result.series:
        console.print(distance_table(series, result.x_axis))
    print_switches(result)
    if result.robustness:
        console.print(robustness_table(result))
    for line in provenance_lines(result):
        console.print(line, soft_wrap=True)
    for p in written:
        console.print(Text(f"wrote {p}"), soft_wrap=True)


def comparison_table(c: Comparison) -> Table:
    near = f"r1–r3 (≤ {c.report.near_limit:g} m)"
    limit = c.report.whole_limit
    edge = c.report.edge
    labels = {
        "near": near,
        "whole": "whole world, uniform in distance" + (f" (≤ {limit:g} m)" if limit is not None else ""),
        "whole_area": "whole world, uniform over the area" + (f" (to {edge:g} m)" if edge is not None else ""),
    }
    table = Table(
        title=f"{c.experiment.name}: ours beside the paper's ({c.report.runs} runs)",
        caption="time found: mean ± sd steps over the runs that found the food; the paper's \"whole world\" "
        "(\"randomly placed anywhere\") stands beside both of ours",
    )
    table.add_column("algorithm")
    table.add_column("food in")
    table.add_column("success\nours", justify="right")
    table.add_column("success\npaper", justify="right")
    table.add_column("time found\nours", justify="right")
    table.add_column("time found\npaper", justify="right")
    for row in c.table:
        ours, paper = row.ours, row.paper
        table.add_row(
            row.algorithm,
            labels.get(row.region, row.region),
            _pct(ours.success_rate) if ours else "—",
            _pct(paper.success_rate) if paper else "—",
            _pm(ours.time_found_mean, ours.time_found_sd) if ours else "—",
            _pm(paper.time_found_mean, paper.time_found_sd) if paper else "—",
        )
    return table


def boundaries_text(c: Comparison) -> Text:
    b = c.boundaries
    pct = f"{c.report.threshold:.0%}"
    basis = {k: f", {v}" for k, v in c.region_basis.items()}
    lines = [
        f"regions found: r1 (every algorithm ≥ {pct}) up to {_metres(b.get('r1'))}{basis.get('r1', '')}; "
        f"r2 (gradient ≥ {pct}) up to {_metres(b.get('r2'))}{basis.get('r2', '')}; "
        f"r3 (sweeper ≥ {pct}) up to {_metres(b.get('r3'))}{basis.get('r3', '')}; r4 beyond"
    ]
    for label, bound in c.intervals.items():
        lines.append(f"  {label}: success falls below one half {boundary_phrase(bound)}")
    return Text("\n".join(lines))


def boundary_phrase(bound: Boundary) -> str:
    """``at 2.31 m (95 % interval 2.10–2.52 m)``, with the open ends in words."""

    where = _boundary_end(bound.estimate)
    where = where if where.endswith("grid") else f"at {where}"
    return f"{where} (95 % interval {_boundary_end(bound.low)} to {_boundary_end(bound.high)}); {basis_word(bound)}"


def basis_word(bound: Boundary) -> str:
    """``measured``, or ``calibrated (swarm.comm_range)``: whether the runs used a default chosen for it."""
    return f"{bound.basis} ({', '.join(bound.calibrated_by)})" if bound.calibrated_by else bound.basis


def adaptive_table(c: Comparison) -> Table:
    table = Table(title="adaptive: phase in which the food was found (paper: gradient in r2, sweeper in r3, "
                  "random walk in r4)")
    for header, justify in (
        ("distance (m)", "right"),
        ("region", "left"),
        ("expected", "left"),
        ("found in phase", "left"),
        ("mostly", "left"),
        ("as expected", "center"),
    ):
        table.add_column(header, justify=justify)  # type: ignore[arg-type]
    for row in c.adaptive:
        counts = ", ".join(f"{k} {v}" for k, v in row.found_in_phase.items()) or "—"
        match = "—" if row.matches is None else ("yes" if row.matches else "no")
        table.add_row(f"{row.distance:g}", row.region, row.expected, counts, row.main or "—", match)
    return table


def register(app: typer.Typer) -> None:
    """Add ``sweep``, ``report`` and ``reproduce`` to ``app``."""
    app.command("sweep")(sweep)
    app.command("report")(report)
    app.command("reproduce")(reproduce)

