"""Resuming a sweep from a runs file: a study carried from one machine (or session) to the next.

When: a long study runs across machines that do not share a disk -- a laptop overnight, a
cluster next week -- or its database was lost and only the committed runs file remains
(``swarmbt report DB --csv runs.csv.gz``). ``swarmbt sweep SWEEP --db NEW.sqlite --resume-from
runs.csv.gz`` copies into the database the file's runs that belong to this sweep's cells and
then runs only what is still missing, exactly as resuming a database does.

Why the check: a runs file, unlike a database, does not record which model computed it. Before any
row is copied, the shortest of them is run again here and its state digest compared with the
file's; a file made by another model version (or edited by hand) is refused rather than mixed into
the table. Rows this sweep would not make (another sweep's cells, a grid point or seed it does not
have) are not copied: they are counted and reported.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from swarmbt.errors import ResultsError

from .store import ResultsStore, RunRow
from .sweepfile import Cell, Sweep

__all__ = ["ResumeOutcome", "resume_from"]


@dataclass(frozen=True)
class ResumeOutcome:
    """What :func:`resume_from` did: rows copied, rows already present, rows of other cells, and
    the run it reran to check the file (``scenario``, food distance, seed, steps run)."""

    copied: int
    present: int
    foreign: int
    checked: tuple[str, float, int, int] | None

    def describe(self, source: Path) -> str:
        """One line for the console."""
        parts = [f"{self.copied} runs copied from {source}"]
        if self.present:
            parts.append(f"{self.present} already in the database")
        if self.foreign:
            parts.append(f"{self.foreign} that this sweep does not make, left out")
        if self.checked is not None:
            name, distance, seed, steps = self.checked
            parts.append(f"checked by rerunning {name} at {distance:g} m, seed {seed} ({steps} steps): same digest")
        return "; ".join(parts)


def resume_from(store: ResultsStore, source: str | Path, sweep: Sweep) -> ResumeOutcome:
    """Copy into ``store`` the runs of ``source`` (a runs file or another database) that belong to
    ``sweep``'s cells, after rerunning the shortest of them and finding its digest unchanged.

    Raises :class:`~swarmbt.errors.ResultsError` if ``source`` cannot be read, or if the rerun's
    state digest differs from the file's (another model computed it). Copying is one transaction.
    """
    path = Path(source)
    cells = {cell.content_hash: cell for cell in sweep.cells}
    with ResultsStore.open(path) as theirs:
        rows = theirs.rows()
    wanted = sweep.keys()
    ours = [row for row in rows if (row.scenario_hash, row.seed) in wanted]
    foreign = len(rows) - len(ours)
    done = store.done_keys(cells)
    new = [row for row in ours if (row.scenario_hash, row.seed) not in done]
    checked = None
    if new:
        probe = min(new, key=lambda row: (row.steps_run, row.scenario_hash, row.seed))
        checked = _check(path, cells[probe.scenario_hash], probe)
    copied = store.insert(new)
    return ResumeOutcome(copied=copied, present=len(ours) - len(new), foreign=foreign, checked=checked)


def _check(path: Path, cell: Cell, row: RunRow) -> tuple[str, float, int, int]:
    """Rerun ``row``'s world and require the stored state digest."""
    from swarmbt.sim import run_scenario

    result = run_scenario(cell.loaded, seed=row.seed, runs=1).runs[0]
    if result.state_digest != row.state_digest:
        raise ResultsError(
            f"{path}: its run of {cell.scenario} at {cell.food_distance:g} m, seed {row.seed}, reran here to "
            f"another state digest ({result.state_digest[:12]}… against the file's {row.state_digest[:12]}…): "
            "the file was made by another model version or changed since; not resuming from it"
        )
    return (cell.scenario, cell.food_distance, row.seed, row.steps_run)
