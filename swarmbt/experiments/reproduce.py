"""Published evaluations, shipped as sweep files, and the paper's numbers to hold ours against.

``swarmbt reproduce hoff2010`` runs ``scenarios/hoff2010-sweep.yaml`` (installed as
``swarmbt.scenarios``, so it is found wherever swarmbt is installed) and compares:

* the table of section 4: per algorithm, success rate and time food found (mean ± sd), for food
  in r1–r3 and anywhere in the world;
* "whole world" both ways: food placed uniformly in distance over the grid (every distance run
  equally often), and food placed uniformly over the world's area out to the arena's edge (each
  distance weighted by the ring of the world it stands for, :func:`.regions.area_weights`); the
  paper says only "randomly placed anywhere";
* the region boundaries, found from our own runs: r2 ends at the largest distance where the
  gradient algorithm still succeeds in at least half its runs, r3 where the sweeper does (and r1
  where every algorithm does); and, interpolated between grid points with a 95 % bootstrap
  interval (:func:`.regions.boundary`), where each algorithm's success falls below one half;
* which algorithm the adaptive swarm was running when it found the food, per distance, against
  what the paper says it should choose: gradient in r1–r2, sweeper in r3, random walk in r4.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from importlib import resources
from pathlib import Path
from typing import Any

from swarmbt.errors import ScenarioError, SwarmBTError, did_you_mean

from .calibrated import CALIBRATED_BASIS, MEASURED_BASIS
from .regions import Boundary
from .report import DISTANCE_KEY, Report, Series, Stats
from .sweepfile import Sweep, load_sweep

__all__ = [
    "EXPERIMENTS",
    "Comparison",
    "Experiment",
    "PaperNumbers",
    "compare",
    "experiment",
    "experiment_sweep",
    "placement_edge",
    "region_basis",
    "sweep_path",
]


@dataclass(frozen=True)
class PaperNumbers:
    """One cell pair of the paper's table: success rate (0–1) and time found, mean ± sd (steps)."""

    success_rate: float
    time_found_mean: float
    time_found_sd: float

    def to_json(self) -> dict[str, float]:
        return {
            "success_rate": self.success_rate,
            "time_found_mean": self.time_found_mean,
            "time_found_sd": self.time_found_sd,
        }


@dataclass(frozen=True)
class Experiment:
    """A published evaluation: its sweep file (a resource of ``swarmbt.scenarios``) and its table."""

    name: str
    title: str
    sweep_file: str
    table: dict[str, dict[str, PaperNumbers]]
    """algorithm -> {"near": r1–r3, "whole": whole world}."""
    whole_limit: float | None = None
    """The paper's own farthest placement: "whole world, uniform in distance" stops here, while the
    sweep may run farther so that "uniform over the area" reaches the arena's edge."""
    gradient: str = "gradient"
    sweeper: str = "sweeper"
    adaptive: str = "adaptive"
    variant: str = "shipped"
    """Which model runs: ``shipped``, or another set of its switches (``literal``: docs/ablation.md)."""


HOFF2010 = Experiment(
    name="hoff2010",
    title="Hoff, Wood & Nagpal, Distributed Colony-Level Algorithm Switching for Robot Swarm Foraging "
    "(DARS 2010), section 4",
    sweep_file="hoff2010-sweep.yaml",
    whole_limit=4.0,
    table={
        "gradient": {"near": PaperNumbers(0.31, 69, 34), "whole": PaperNumbers(0.20, 69, 34)},
        "sweeper": {"near": PaperNumbers(0.82, 6500, 3900), "whole": PaperNumbers(0.32, 7300, 3500)},
        "adaptive": {"near": PaperNumbers(0.86, 5500, 3700), "whole": PaperNumbers(0.46, 9200, 6000)},
    },
)

EXPERIMENTS: dict[str, Experiment] = {HOFF2010.name: HOFF2010}

VARIANTS: dict[str, dict[str, Experiment]] = {
    HOFF2010.name: {
        "literal": replace(
            HOFF2010,
            sweep_file="hoff2010-literal-sweep.yaml",
            gradient="literal-gradient",
            sweeper="literal-sweeper",
            adaptive="literal-adaptive",
            variant="literal",
            table={f"literal-{algorithm}": numbers for algorithm, numbers in HOFF2010.table.items()},
        ),
    },
}
"""Each experiment's other variants: the same evaluation on another set of the model's switches
(``literal``: the paper as written, every addition off, scenarios/literal/)."""


def experiment(name: str, variant: str = "shipped") -> Experiment:
    """The experiment called ``name`` in ``variant``; a :class:`ScenarioError` with a did-you-mean otherwise."""
    try:
        exp = EXPERIMENTS[name]
    except KeyError:
        raise ScenarioError(
            f"no experiment '{name}'; known: {', '.join(sorted(EXPERIMENTS))}",
            hint=did_you_mean(name, EXPERIMENTS),
        ) from None
    if variant == exp.variant:
        return exp
    others = VARIANTS.get(name, {})
    if variant not in others:
        known = ", ".join([exp.variant, *sorted(others)])
        raise ScenarioError(
            f"experiment '{name}' has no variant '{variant}'; known: {known}",
            hint=did_you_mean(variant, [exp.variant, *others]),
        )
    return others[variant]


def sweep_path(exp: Experiment) -> Path:
    """The installed sweep file of ``exp`` (its scenario files lie beside it)."""
    resource = resources.files("swarmbt.scenarios").joinpath(exp.sweep_file)
    if not isinstance(resource, Path):
        raise SwarmBTError(
            f"swarmbt.scenarios is not installed as plain files ({resource!r}); reinstall swarmbt "
            "from a wheel or a source tree"
        )
    if not resource.is_file():
        raise SwarmBTError(f"the sweep file of experiment '{exp.name}' is missing: {resource}")
    return resource


def experiment_sweep(
    exp: Experiment,
    *,
    runs: int | None = None,
    distances: Sequence[float] | None = None,
    steps: int | None = None,
) -> Sweep:
    """The loaded sweep of ``exp`` with ``runs`` seeds per point (default: the file's count).

    For smoke tests: ``distances`` keeps only those food distances of the grid (the same cells as
    the full sweep, so their runs count towards it), ``steps`` caps every world's steps (other
    cells than the full sweep's: capped runs are not the evaluation's runs).
    """
    only = {DISTANCE_KEY: list(distances)} if distances is not None else None
    return load_sweep(sweep_path(exp), seed_count=runs, steps=steps, only=only)


def placement_edge(sweep: Sweep) -> float:
    """The farthest a food centre can lie from the nest in ``sweep``'s worlds: arena radius − food radius.

    The smallest over the sweep's cells, so the area weighting never reaches past any world's wall.
    """
    return min(c.loaded.model.world.circle_radius - c.loaded.model.world.sources[0].radius for c in sweep.cells)


# -- the comparison -----------------------------------------------------------------------------------


@dataclass(frozen=True)
class TableRow:
    """Our numbers and the paper's for one algorithm over one range ("near": r1–r3, "whole")."""

    algorithm: str
    region: str
    ours: Stats | None
    paper: PaperNumbers | None
    """For "whole_area" the paper's "whole world" (the paper does not say how it placed the food)."""

    def to_json(self) -> dict[str, Any]:
        return {
            "algorithm": self.algorithm,
            "region": self.region,
            "ours": self.ours.to_json() if self.ours is not None else None,
            "paper": self.paper.to_json() if self.paper is not None else None,
        }


@dataclass(frozen=True)
class PhaseRow:
    """Where the adaptive swarm found the food at one distance, and where the paper expects it."""

    distance: float
    region: str
    expected: str
    found_in_phase: dict[str, int]
    runs: int
    main: str | None

    @property
    def matches(self) -> bool | None:
        return None if self.main is None else self.main == self.expected

    def to_json(self) -> dict[str, Any]:
        return {
            "distance": self.distance,
            "region": self.region,
            "expected_phase": self.expected,
            "found_in_phase": self.found_in_phase,
            "runs": self.runs,
            "main_phase": self.main,
            "matches": self.matches,
        }


@dataclass(frozen=True)
class Comparison:
    """Our report of an experiment beside the paper's numbers."""

    experiment: Experiment
    report: Report
    table: tuple[TableRow, ...]
    boundaries: dict[str, float | None]
    adaptive: tuple[PhaseRow, ...]
    intervals: dict[str, Boundary] = field(default_factory=dict)
    """Algorithm label -> where its success falls below one half, with a 95 % interval."""
    region_basis: dict[str, str] = field(default_factory=dict)
    """``r1``-``r3`` -> ``measured`` or ``calibrated`` (:mod:`.calibrated`): r2 as the gradient's
    boundary, r3 as the sweeper's, r1 calibrated when either is."""

    def to_json(self) -> dict[str, Any]:
        return {
            "experiment": self.experiment.name,
            "title": self.experiment.title,
            "table": [r.to_json() for r in self.table],
            "boundaries": self.boundaries,
            "boundary_intervals": {k: b.to_json() for k, b in self.intervals.items()},
            "region_basis": dict(self.region_basis),
            "adaptive_phases": [r.to_json() for r in self.adaptive],
            "report": self.report.to_json(),
        }


def _all_succeed(report: Report, d: float) -> bool:
    stats = [s.at(d) for s in report.series]
    return bool(stats) and all(
        st is not None and st.success_rate is not None and st.success_rate >= report.threshold for st in stats
    )


def region_of(distance: float, boundaries: dict[str, float | None]) -> str:
    """``r1``…``r4`` for a food distance, given the boundaries found (a missing one is an empty region)."""
    for name in ("r1", "r2", "r3"):
        edge = boundaries.get(name)
        if edge is not None and distance <= edge + 1e-9:
            return name
    return "r4"


REGIONS = {"near": "near", "whole": "whole", "whole_area": "whole_area"}
"""Table rows -> the :class:`~.report.Series` attribute holding them: r1–r3, the whole world with
food uniform in distance, and the whole world with food uniform over the area."""

EXPECTED_PHASE = {"r1": "gradient", "r2": "gradient", "r3": "sweeper", "r4": "random_walk"}
"""The phase the paper says the adaptive swarm runs in each region (section 4)."""


def compare(exp: Experiment, report: Report) -> Comparison:
    """Set ``report`` (of ``exp``'s sweep) beside the paper's table; find the region boundaries."""
    rows: list[TableRow] = []
    labels = [s.label for s in report.series]
    order = [a for a in exp.table if a in labels] + [a for a in labels if a not in exp.table]
    for algorithm in order:
        series = report.get(algorithm)
        paper = exp.table.get(algorithm, {})
        for region in REGIONS:
            ours = None if series is None else getattr(series, REGIONS[region])
            rows.append(TableRow(algorithm, region, ours, paper.get("near" if region == "near" else "whole")))
    gradient, sweeper = report.get(exp.gradient), report.get(exp.sweeper)
    r1 = None
    for d in report.distances:
        if _all_succeed(report, d):
            r1 = d
        else:
            break
    boundaries: dict[str, float | None] = {
        "r1": r1,
        "r2": gradient.reach if gradient is not None else None,
        "r3": sweeper.reach if sweeper is not None else None,
    }
    phases: list[PhaseRow] = []
    adaptive = report.get(exp.adaptive)
    if adaptive is not None:
        for d, st in adaptive.by_distance:
            region = region_of(d, boundaries)
            phases.append(
                PhaseRow(
                    distance=d,
                    region=region,
                    expected=EXPECTED_PHASE[region],
                    found_in_phase=dict(st.found_in_phase),
                    runs=st.runs,
                    main=st.main_phase,
                )
            )
    intervals = {s.label: s.boundary for s in report.series if s.boundary is not None}
    return Comparison(exp, report, tuple(rows), boundaries, tuple(phases), intervals,
                      region_basis(gradient, sweeper))


def region_basis(gradient: Series | None, sweeper: Series | None) -> dict[str, str]:
    """Whether each region's edge rests on a default chosen for it: r2 on the gradient's boundary,
    r3 on the sweeper's, r1 (where every algorithm works) on both."""
    def basis(s: Series | None) -> str:
        return s.boundary.basis if s is not None and s.boundary is not None else MEASURED_BASIS

    r2, r3 = basis(gradient), basis(sweeper)
    r1 = CALIBRATED_BASIS if CALIBRATED_BASIS in (r2, r3) else MEASURED_BASIS
    return {"r1": r1, "r2": r2, "r3": r3}
