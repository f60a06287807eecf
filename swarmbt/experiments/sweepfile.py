"""Sweep files: scenarios × a grid of dotted scenario keys × seeds (docs/contracts.md).

A sweep file names scenario files (paths relative to the sweep file), the seeds every grid point
runs, an optional step cap and a grid::

    name: hoff2010
    scenarios: [gradient.yaml, sweeper.yaml, adaptive.yaml]
    seeds: 100                  # or {start: 0, count: 100}
    steps: 40000                # optional: replaces each scenario's own `steps`
    grid:
      world.food.distance: [1.0, 1.25, 1.5]
    series: {every: 100}        # optional: store each run's time series (docs/experiments.md)

Instead of ``grid``, ``grids`` lists several grids, each expanded on its own (a study that varies
one key only where another takes one value): the cells are the union of the grids' cells, a cell
two grids share running once. ``grid: G`` is ``grids: [G]``.

A grid may also hold ``per_scenario``: for some of the sweep's scenario files (named as in
``scenarios``), dotted keys with one value each, applied to that scenario's cells of that grid
only, after the grid's own values. A study whose sizes are grids gives each algorithm its own
step cap and its own size-dependent keys so::

    grids:
      - swarm.robots: [50]
        world.food.distance: [2.0, 3.0]
        per_scenario:
          gradient.yaml: {steps: 4000, stop.quiet_for: 500}
          adaptive.yaml: {steps: 38000, signals.walker_gradient.gradient.max_hops: 13}

A key a grid varies, ``extends``, or ``steps`` when the sweep sets its own, cannot also be set
per scenario; a scenario file the sweep does not list is an error at its key path.

Loading it does all the checking up front, before anything runs: the file's own format (pydantic,
``extra="forbid"``, located through :func:`~swarmbt.scenario.explain.explain_validation_error`),
then every (scenario, grid point) *cell* is built exactly as ``swarmbt run --set`` would build it.
A grid value is recorded in the scenario's position map as coming from its line in the sweep file,
so a bad value (``world.food.distance: [9]`` in a 5 m arena) is reported at that line; a problem
inside the scenario itself is reported in the scenario file, with the grid point named.

Each cell's ``content_hash`` is the hash of the scenario *after* the grid values and the sweep's
``steps`` are applied: it identifies exactly what ran, so it is the key of the results database.
"""

from __future__ import annotations

import copy
import dataclasses
import itertools
import json
import math
import warnings
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Annotated, Any

from pydantic import BaseModel, ConfigDict, Discriminator, Field, Tag, ValidationError, model_validator

from swarmbt.errors import KeyPath, Location, ScenarioError, ScenarioWarning
from swarmbt.scenario import shipped
from swarmbt.scenario.explain import ScenarioErrors, combine, explain_validation_error
from swarmbt.scenario.loader import LoadedScenario, build_scenario, load_document, locate
from swarmbt.scenario.model import Scenario
from swarmbt.scenario.overrides import set_value
from swarmbt.scenario.yamlsafe import PositionMap, load_yaml_file, read_text

__all__ = [
    "DEFAULT_SERIES_EVERY",
    "Cell",
    "SeedRange",
    "SeriesSpec",
    "Sweep",
    "SweepFile",
    "load_sweep",
    "sweep_from_document",
]

MAX_CELLS = 100_000
"""Largest number of (scenario, grid point) cells a sweep may expand to."""
MAX_SEEDS = 1_000_000
"""Largest seed count of one sweep."""

_CONFIG = ConfigDict(extra="forbid", frozen=True, strict=True, allow_inf_nan=False)
_NAME = r"^[A-Za-z_][A-Za-z0-9_\-]*$"
_GRID_KEY = r"^[A-Za-z_][A-Za-z0-9_\-]*(\.[A-Za-z0-9_\-]+)*$"
FORBIDDEN_GRID_KEYS = ("extends",)
"""Top-level scenario keys a grid may not vary (``extends`` is resolved before the grid applies)."""


class SeedRange(BaseModel):
    """Seeds ``start … start + count - 1``."""

    model_config = _CONFIG

    start: Annotated[int, Field(ge=0, description="first seed")] = 0
    count: Annotated[int, Field(ge=1, le=MAX_SEEDS, description="number of seeds")]


DEFAULT_SERIES_EVERY = 100
"""The series stride of a sweep whose ``series:`` names none: every 100th step (measured in
docs/experiments.md, "Time series in sweeps": about 450 bytes a run for the paper's scenarios, 2 MB
for its whole evaluation)."""
MAX_SERIES_EVERY = 100_000_000
"""Largest series stride (the largest sweep step cap: a stride beyond it records only step 0 and
each world's last step, as this one does)."""


class SeriesSpec(BaseModel):
    """``series: {every: K}``: store every run's time series, at step 0, every K-th step and its last."""

    model_config = _CONFIG

    every: Annotated[int, Field(ge=1, le=MAX_SERIES_EVERY, description="steps between two recorded rows")] = (
        DEFAULT_SERIES_EVERY
    )


PER_SCENARIO = "per_scenario"
"""The grid key whose value maps scenario files to the keys set for them in that grid's cells."""

GridKey = Annotated[str, Field(pattern=_GRID_KEY)]
GridValues = Annotated[list[Any], Field(min_length=1, max_length=10_000)]
PerScenario = dict[Annotated[str, Field(min_length=1)], dict[GridKey, Any]]
GridEntry = Annotated[
    Annotated[GridValues, Tag("values")] | Annotated[PerScenario, Tag("per_scenario")],
    Discriminator(lambda v: "per_scenario" if isinstance(v, dict) else "values"),
]
"""A grid key's entry: the values it takes (a list), or, for :data:`PER_SCENARIO`, a mapping."""
Grid = dict[GridKey, GridEntry]


class SweepFile(BaseModel):
    """The sweep file format (contract keys: name, scenarios, seeds, steps, grid)."""

    model_config = _CONFIG

    name: Annotated[
        str, Field(min_length=1, max_length=200, pattern=_NAME, description="names the results database")
    ]
    description: str | None = None
    scenarios: Annotated[
        list[Annotated[str, Field(min_length=1)]],
        Field(min_length=1, description="scenario files, relative to the sweep file"),
    ]
    seeds: Annotated[int, Field(ge=1, le=MAX_SEEDS)] | SeedRange = Field(
        description="a seed count (seeds 0 … count-1), or {start, count}"
    )
    steps: Annotated[int, Field(ge=1, le=100_000_000)] | None = Field(
        default=None, description="step cap for every scenario (default: each scenario's own)"
    )
    grid: Grid = Field(
        default_factory=dict,
        description=f"dotted scenario key -> the values it takes; '{PER_SCENARIO}': scenario file -> "
        "{dotted key: value} for that scenario's cells",
    )
    grids: Annotated[list[Grid], Field(min_length=1, max_length=100)] | None = Field(
        default=None, description="several grids instead of one: the union of their cells"
    )

    series: SeriesSpec | None = Field(
        default=None,
        description="store each run's time series in the results database: {every: K} (default "
        f"{DEFAULT_SERIES_EVERY})",
    )

    @model_validator(mode="after")
    def _one_kind_of_grid(self) -> SweepFile:
        if self.grids is not None and self.grid:
            raise ValueError("give grid or grids, not both")
        return self

    def _written_grids(self) -> list[tuple[KeyPath, Grid]]:
        if self.grids is None:
            return [(("grid",), self.grid)]
        return [(("grids", i), g) for i, g in enumerate(self.grids)]

    def all_grids(self) -> list[tuple[KeyPath, dict[str, list[Any]]]]:
        """Each grid's varied keys with the key path it is written at: ``grid``, or ``grids[i]``
        (:data:`PER_SCENARIO` left out: :meth:`per_scenario`)."""
        return [(at, {k: v for k, v in g.items() if isinstance(v, list)}) for at, g in self._written_grids()]

    def per_scenario(self, at: KeyPath) -> dict[str, dict[str, Any]]:
        """The grid at ``at``'s :data:`PER_SCENARIO` mapping (scenario file -> {dotted key: value})."""
        for where, g in self._written_grids():
            if where == at:
                entry = g.get(PER_SCENARIO)
                return entry if isinstance(entry, dict) else {}
        return {}

    @property
    def seed_range(self) -> range:
        if isinstance(self.seeds, int):
            return range(self.seeds)
        return range(self.seeds.start, self.seeds.start + self.seeds.count)


def _check_grid(spec: SweepFile, positions: PositionMap) -> None:
    """Grid keys the grid may vary; values finite and each listed once (else two cells are one);
    per-scenario keys of listed scenarios, set once."""
    for at, written in spec._written_grids():
        for key, entry in written.items():
            if isinstance(entry, dict) and key != PER_SCENARIO:
                raise locate(ScenarioError(f"'{key}' must list the values it takes, not a mapping (only "
                                           f"'{PER_SCENARIO}' maps scenario files to keys)", (*at, key)),
                             positions)
            if key == PER_SCENARIO and not isinstance(entry, dict):
                raise locate(ScenarioError(f"'{PER_SCENARIO}' maps scenario files to {{key: value}}, "
                                           "got a list", (*at, key)), positions)
    for at, grid in spec.all_grids():
        _check_one_grid(spec, grid, at, positions)
        _check_per_scenario(spec, grid, at, positions)


def _check_per_scenario(spec: SweepFile, grid: dict[str, list[Any]], at: KeyPath, positions: PositionMap) -> None:
    for scenario_file, settings in spec.per_scenario(at).items():
        where: KeyPath = (*at, PER_SCENARIO, scenario_file)
        if scenario_file not in spec.scenarios:
            raise locate(
                ScenarioError(f"'{scenario_file}' is not one of the sweep's scenarios "
                              f"({', '.join(spec.scenarios)})", where),
                positions,
            )
        for key, value in settings.items():
            top = key.split(".")[0]
            if top in FORBIDDEN_GRID_KEYS:
                raise locate(ScenarioError(f"'{top}' cannot be set per scenario: it is resolved before the "
                                           "grid applies", (*where, key)), positions)
            if spec.steps is not None and top == "steps":
                raise locate(ScenarioError("'steps' is set by the sweep's own 'steps' key; set it per scenario "
                                           "or there, not both", (*where, key)), positions)
            clash = [k for k in grid if k == key or k.startswith(key + ".") or key.startswith(k + ".")]
            if clash:
                raise locate(ScenarioError(f"'{key}' is varied by this grid ('{clash[0]}'): vary it or set it "
                                           "per scenario, not both", (*where, key)), positions)
            if not _finite(value):
                raise locate(ScenarioError(f"values must be finite numbers, got {value!r}", (*where, key)),
                             positions)


def _check_one_grid(spec: SweepFile, grid: dict[str, list[Any]], at: KeyPath, positions: PositionMap) -> None:
    for key, values in grid.items():
        top = key.split(".")[0]
        if top in FORBIDDEN_GRID_KEYS:
            raise locate(
                ScenarioError(f"'{top}' cannot be varied by a grid: it is resolved before the grid applies",
                              (*at, key)),
                positions,
            )
        if spec.steps is not None and top == "steps":
            raise locate(
                ScenarioError("'steps' is set by the sweep's own 'steps' key; vary it in the grid or set it "
                              "there, not both", (*at, key)),
                positions,
            )
        seen: dict[str, int] = {}
        for i, value in enumerate(values):
            if not _finite(value):
                raise locate(ScenarioError(f"values must be finite numbers, got {value!r}", (*at, key, i)),
                             positions)
            canon = _canonical(value)
            if canon in seen:
                raise locate(
                    ScenarioError(
                        f"the value {_show(value)} is listed twice (also at [{seen[canon]}]): "
                        "each grid value runs once",
                        (*at, key, i),
                    ),
                    positions,
                )
            seen[canon] = i


def _finite(value: Any) -> bool:
    if isinstance(value, float):
        return math.isfinite(value)
    if isinstance(value, list):
        return all(_finite(v) for v in value)
    if isinstance(value, dict):
        return all(_finite(v) for v in value.values())
    return True


def _numeric(value: Any) -> Any:
    """``2`` and ``2.0`` compare equal (as in Python), so they count as the same grid value."""
    if isinstance(value, int) and not isinstance(value, bool):
        return float(value)
    if isinstance(value, list):
        return [_numeric(v) for v in value]
    if isinstance(value, dict):
        return {k: _numeric(v) for k, v in value.items()}
    return value


def _canonical(value: Any) -> str:
    return json.dumps(_numeric(value), sort_keys=True, separators=(",", ":"))


def _show(value: Any) -> str:
    return json.dumps(value, sort_keys=True) if not isinstance(value, str) else value


# -- the loaded sweep ---------------------------------------------------------------------------------


@dataclass(frozen=True)
class Cell:
    """One scenario at one grid point: what a batch of worlds (one per seed) runs.

    ``scenario_file`` is the path as written in the sweep file; ``grid`` maps each dotted grid key
    to this cell's value; ``loaded`` is the scenario with the grid values (and the sweep's
    ``steps``) applied -- validated and checked.
    """

    index: int
    scenario_file: str
    grid: Mapping[str, Any]
    loaded: LoadedScenario
    settings: Mapping[str, Any] = dataclasses.field(default_factory=dict)
    """The grid's :data:`PER_SCENARIO` keys for this scenario (applied after ``grid``)."""

    @property
    def scenario(self) -> str:
        """The scenario's ``name`` (the algorithm, in the report)."""
        return self.loaded.model.name

    @property
    def content_hash(self) -> str:
        return self.loaded.content_hash

    @property
    def food_distance(self) -> float:
        """The report's x-axis: the first food source's distance from the nest's centre -- its
        ``distance``, or, for a source placed ``at`` a point, that point's distance from the nest.
        Other sources do not enter it; ``swarmbt report --group-by KEY`` groups by a grid key instead."""
        world = self.loaded.model.world
        first = world.sources[0]
        if first.at is None:
            return float(first.distance)
        return math.hypot(first.at[0] - world.nest.at[0], first.at[1] - world.nest.at[1])

    @property
    def steps(self) -> int:
        """The step cap the cell's worlds run to."""
        return int(self.loaded.model.steps)

    def describe(self) -> str:
        """``gradient.yaml at world.food.distance=1.5`` for messages (and ``with steps=4000`` for
        its per-scenario keys)."""
        text = self.scenario_file
        if self.grid:
            text += " at " + ", ".join(f"{k}={_show(v)}" for k, v in self.grid.items())
        if self.settings:
            text += " with " + ", ".join(f"{k}={_show(v)}" for k, v in self.settings.items())
        return text


@dataclass(frozen=True)
class Sweep:
    """A loaded sweep file: every cell built and checked, and the seeds each cell runs."""

    name: str
    path: Path | None
    spec: SweepFile
    seeds: tuple[int, ...]
    cells: tuple[Cell, ...]
    warnings: tuple[str, ...] = ()

    @property
    def runs(self) -> int:
        """Worlds in the whole sweep: cells × seeds."""
        return len(self.cells) * len(self.seeds)

    @property
    def scenarios(self) -> tuple[str, ...]:
        """Scenario names in the order of the sweep file."""
        out: list[str] = []
        for cell in self.cells:
            if cell.scenario not in out:
                out.append(cell.scenario)
        return tuple(out)

    @property
    def series_every(self) -> int | None:
        """The stride of the time series the sweep stores with each run, or ``None``: no series."""
        return self.spec.series.every if self.spec.series is not None else None

    def keys(self) -> set[tuple[str, int]]:
        """Every (content hash, seed) the sweep produces: the rows of a finished sweep."""
        return {(c.content_hash, s) for c in self.cells for s in self.seeds}


def load_sweep(
    path: str | Path,
    *,
    seed_count: int | None = None,
    steps: int | None = None,
    only: Mapping[str, Sequence[Any]] | None = None,
    series_every: int | None = None,
) -> Sweep:
    """Load and check the sweep file at ``path`` and every cell it expands to.

    ``seed_count`` replaces the file's seed count (keeping its ``start``): ``reproduce --runs N``.
    ``steps`` replaces the sweep's step cap (``reproduce --steps N``; the cells' content hashes
    change with it, as with the file's own ``steps``). ``only`` keeps, for each grid key it names,
    only the listed values (``reproduce --distances``): a subset of the grid, whose cells are the
    very cells of the full sweep (same content hashes, so their runs are shared with it).
    ``series_every`` stores each run's time series with that stride, whatever the file's
    ``series:`` says (``sweep --series-every K``); it does not change the cells or their hashes.
    Raises :class:`ScenarioError` with the file, line and column of the first problem found.
    """
    if not Path(path).exists() and (packaged := shipped.find(str(path), ("sweep",))) is not None:
        path = packaged  # a shipped sweep by name (hoff2010-sweep), when no such file exists
    data, positions = load_yaml_file(path)
    return sweep_from_document(data, positions, path=Path(path), seed_count=seed_count, steps=steps, only=only,
                               series_every=series_every)


def sweep_from_document(
    data: dict[str, Any],
    positions: PositionMap,
    *,
    path: Path | None,
    seed_count: int | None = None,
    steps: int | None = None,
    only: Mapping[str, Sequence[Any]] | None = None,
    series_every: int | None = None,
) -> Sweep:
    """Validate a parsed sweep document and build its cells (``load_sweep`` after reading)."""
    try:
        spec = SweepFile.model_validate(data)
    except ValidationError as exc:
        raise explain_validation_error(exc, data, positions, SweepFile) from None
    if steps is not None:
        if steps < 1:
            raise ScenarioError(f"the step cap must be at least 1, got {steps}")
        spec = spec.model_copy(update={"steps": steps})
    if series_every is not None:
        if not 1 <= series_every <= MAX_SERIES_EVERY:
            raise ScenarioError(f"the series stride must be 1 to {MAX_SERIES_EVERY}, got {series_every}")
        spec = spec.model_copy(update={"series": SeriesSpec(every=series_every)})
    _check_grid(spec, positions)
    seeds = spec.seed_range
    if seed_count is not None:
        if seed_count < 1:
            raise ScenarioError(f"the seed count must be at least 1, got {seed_count}")
        seeds = range(seeds.start, seeds.start + seed_count)
    base_dir = path.parent if path is not None else Path.cwd()
    grids = _subset(spec, only or {})
    cells_per_scenario = sum(math.prod(len(v) for v in values.values()) for _, values in grids)
    if cells_per_scenario * len(spec.scenarios) > MAX_CELLS:
        raise locate(
            ScenarioError(
                f"the grid expands to {cells_per_scenario * len(spec.scenarios)} cells; at most "
                f"{MAX_CELLS} are allowed",
                grids[0][0][:1],
            ),
            positions,
        )
    cells: list[Cell] = []
    found_warnings: list[str] = []
    names: dict[str, int] = {}
    hashes: dict[str, Cell] = {}
    grid_of: dict[str, int] = {}  # the grid each cell was first made by
    for i, scenario_file in enumerate(spec.scenarios):
        where = positions.find(("scenarios", i)) or Location(str(path) if path else None)
        scenario_path = _resolve(base_dir, scenario_file)
        if scenario_path.resolve() in {_resolve(base_dir, f).resolve() for f in spec.scenarios[:i]}:
            raise ScenarioError(f"scenario file '{scenario_file}' is listed twice", ("scenarios", i), where)
        if not scenario_path.is_file():
            try:
                read_text(scenario_path)
            except ScenarioError as exc:
                problem, hint = exc.message, exc.hint
            else:  # pragma: no cover - is_file() was false but the file reads: a race
                problem, hint = "cannot be read", None
            shown = f"'{scenario_file}'"
            if str(scenario_path) != scenario_file:
                shown += f" ({scenario_path})"
            raise ScenarioError(f"scenario file {shown}: {problem}", ("scenarios", i), where, hint)
        document, doc_positions = load_document(scenario_path)
        if spec.steps is not None:
            set_value(document, doc_positions, ["steps"], spec.steps, source="sweep steps")
            doc_positions.set_all(("steps",), positions.find(("steps",)) or where)
        for g, (at, grid_values) in enumerate(grids):
            for point in itertools.product(*grid_values.values()):
                grid = dict(zip(grid_values.keys(), point, strict=True))
                cell = _build_cell(len(cells), scenario_file, scenario_path, document, doc_positions, grid, at,
                                   spec, positions)
                name = cell.scenario
                if name in names and names[name] != i:
                    raise ScenarioError(
                        f"scenario '{name}' ({scenario_file}) has the same name as "
                        f"'{spec.scenarios[names[name]]}': results are grouped by scenario name, so "
                        "give each scenario of a sweep its own name",
                        ("scenarios", i),
                        where,
                    )
                names[name] = i
                if cell.content_hash in hashes:
                    if grid_of[cell.content_hash] != g:  # two grids share the cell: it runs once
                        continue
                    raise ScenarioError(
                        f"{cell.describe()} and {hashes[cell.content_hash].describe()} are the same scenario "
                        "(equal content hash): remove one of the grid values",
                        at,
                        positions.find(at) or where,
                    )
                hashes[cell.content_hash] = cell
                grid_of[cell.content_hash] = g
                for w in cell.loaded.warnings:
                    text = f"{scenario_file}: {w}"
                    if text not in found_warnings:
                        found_warnings.append(text)
                cells.append(cell)
    return Sweep(
        name=spec.name,
        path=path,
        spec=spec,
        seeds=tuple(seeds),
        cells=tuple(cells),
        warnings=tuple(found_warnings),
    )


def _subset(spec: SweepFile, only: Mapping[str, Sequence[Any]]) -> list[tuple[KeyPath, dict[str, list[Any]]]]:
    """Each grid (with its key path) with ``only`` applied: for each key it names, the listed values,
    in the file's order (each compared as grid values are: ``2`` and ``2.0`` are one value). A key
    must be varied by some grid; of several grids, those varying it keep the listed values (a grid
    left with none of them is dropped) and the others are kept whole."""
    grids = [(at, {k: list(v) for k, v in g.items()}) for at, g in spec.all_grids()]
    for key, wanted in only.items():
        having = [values for _, values in grids if key in values]
        if not having:
            known = ", ".join(dict.fromkeys(k for _, values in grids for k in values)) or "nothing"
            raise ScenarioError(
                f"sweep '{spec.name}' has no grid key '{key}' to take a subset of (its grid varies {known})"
            )
        if not wanted:
            raise ScenarioError(f"the subset of grid key '{key}' is empty")
        listed = [v for values in having for v in values[key]]
        grid = {_canonical(v): v for v in listed}
        missing = [w for w in wanted if _canonical(w) not in grid]
        if missing:
            shown = ", ".join(_show(v) for v in dict.fromkeys(grid.values()))
            raise ScenarioError(
                f"{', '.join(_show(m) for m in missing)} {'is' if len(missing) == 1 else 'are'} not among the "
                f"values of grid key '{key}' in sweep '{spec.name}': {shown}"
            )
        keep = {_canonical(w) for w in wanted}
        for values in having:
            values[key] = [v for v in values[key] if _canonical(v) in keep]
        grids = [(at, values) for at, values in grids if all(values.values()) or not values]
    return grids


def _resolve(base_dir: Path, name: str) -> Path:
    p = Path(name)
    return p if p.is_absolute() else base_dir / p


def _build_cell(
    index: int,
    scenario_file: str,
    scenario_path: Path,
    document: dict[str, Any],
    doc_positions: PositionMap,
    grid: dict[str, Any],
    at: KeyPath,
    spec: SweepFile,
    sweep_positions: PositionMap,
) -> Cell:
    data = copy.deepcopy(document)
    pos = doc_positions.copy()
    top_level = [f.alias or n for n, f in Scenario.model_fields.items()]
    grid_locations: dict[KeyPath, Location] = {}
    settings = spec.per_scenario(at).get(scenario_file, {})
    applied: list[tuple[str, Any, KeyPath, KeyPath]] = [
        (key, value, (*at, key), (*at, key, _index_of(dict(spec.all_grids())[at][key], value)))
        for key, value in grid.items()
    ] + [
        (key, value, (*at, PER_SCENARIO, scenario_file, key), (*at, PER_SCENARIO, scenario_file, key))
        for key, value in settings.items()
    ]
    for key, value, key_at, value_at in applied:
        key_loc = sweep_positions.find(key_at, key=True) or Location()
        value_loc = sweep_positions.find(value_at) or key_loc
        try:
            key_path = set_value(data, pos, key.split("."), copy.deepcopy(value), source=f"grid {key}",
                                 top_level=top_level)
        except ScenarioError as exc:
            raise ScenarioError(
                f"grid key '{key}' cannot be applied to {scenario_file}: {exc.message}",
                key_at,
                key_loc,
                exc.hint,
            ) from None
        pos.set_all(key_path, value_loc)
        grid_locations[key_path] = value_loc
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", ScenarioWarning)
            loaded = build_scenario(data, pos, path=scenario_path)
    except ScenarioError as exc:
        raise _in_cell(exc, scenario_file, {**grid, **settings}, grid_locations) from None
    return Cell(index=index, scenario_file=scenario_file, grid=grid, loaded=loaded, settings=dict(settings))


def _index_of(values: list[Any], value: Any) -> int:
    for i, v in enumerate(values):
        if v is value:
            return i
    return values.index(value)


def _in_cell(
    exc: ScenarioError, scenario_file: str, grid: dict[str, Any], grid_locations: dict[KeyPath, Location]
) -> ScenarioError:
    """``exc`` with the grid point named, so an error inside a scenario says which cell it is.

    An error about a mapping that holds a grid key (``world`` rejecting a food distance the grid
    set) points at the grid value in the sweep file, since that is what has to change.
    """
    if not grid:
        return exc
    point = ", ".join(f"{k}={_show(v)}" for k, v in grid.items())
    suffix = f" [{scenario_file} at grid point {point}]"

    def one(e: ScenarioError) -> ScenarioError:
        location = e.location
        path = tuple(e.path)
        for key_path, loc in grid_locations.items():
            if path and key_path[: len(path)] == path:
                location = loc
                break
        return dataclasses.replace(e, message=e.message + suffix, location=location)

    if isinstance(exc, ScenarioErrors):
        return combine([one(e) for e in exc.errors])
    return one(exc)
