"""The scenario format as frozen pydantic models.

These models are the single definition of what a scenario file may contain: the loader validates
against them, ``swarmbt schema`` prints their JSON Schema, and the simulation reads them. Every model
forbids unknown keys and non-finite numbers, and runs in strict mode so that ``robots: "20"`` is an
error rather than a silent conversion. Defaults are listed in ``docs/scenario-format.md`` (the
reasons in ``docs/calibration.md``); the numbers here must match that page (a test checks).
"""

from __future__ import annotations

import json
import math
from typing import Annotated, Any, Literal

from pydantic import BaseModel, ConfigDict, Field, model_validator

from swarmbt.fault_modes import FAULT_MODES as FAULT_MODES  # re-exported: these were defined here
from swarmbt.fault_modes import LINK_FAULTS as LINK_FAULTS
from swarmbt.fault_modes import ROBOT_FAULTS as ROBOT_FAULTS

_CONFIG = ConfigDict(extra="forbid", frozen=True, strict=True, allow_inf_nan=False)

PositiveFloat = Annotated[float, Field(gt=0)]
Probability = Annotated[float, Field(ge=0, lt=1)]
Name = Annotated[str, Field(min_length=1, max_length=200, pattern=r"^[A-Za-z_][A-Za-z0-9_\-]*$")]


class _Model(BaseModel):
    model_config = _CONFIG


Point = tuple[float, float]
"""``[x, y]`` in metres, world frame (x east, y north; the origin is the arena's centre)."""
Coordinate = Annotated[float, Field(ge=-1000, le=1000)]
BoundedPoint = tuple[Coordinate, Coordinate]


class NestSpec(_Model):
    """The nest: a disc, at the origin unless ``at`` says otherwise. Robots touching it sense ``at_nest``."""

    radius: Annotated[float, Field(gt=0, le=100, description="nest radius, metres")] = 0.15
    at: BoundedPoint = Field(default=(0.0, 0.0), description="the nest's centre [x, y], metres")


class FoodSpec(_Model):
    """One food source: a disc placed ``distance`` metres from the nest at ``bearing``, or ``at`` a point.

    ``units`` omitted: endless (the paper's source). With ``units``, the source is gone once that
    many units have been picked up. ``appears``: the first step at which the source is there.
    """

    distance: Annotated[float, Field(ge=0, le=1000, description="metres from the nest centre")] = 2.0
    bearing: float | Literal["random"] = Field(
        default="random", description="radians anticlockwise from east, or 'random' (drawn from the seed)"
    )
    at: BoundedPoint | None = Field(
        default=None, description="the source's centre [x, y] (instead of distance and bearing)"
    )
    radius: Annotated[float, Field(gt=0, le=100, description="food disc radius, metres")] = 0.1
    units: Annotated[int, Field(ge=1, le=10_000_000)] | None = Field(
        default=None, description="food units in the source (omitted: endless)"
    )
    appears: Annotated[int, Field(ge=0, le=10_000_000)] = Field(
        default=0, description="the step from which the source is there (0: from the start)"
    )

    @model_validator(mode="after")
    def _one_placement(self) -> FoodSpec:
        if self.at is not None:
            given = [k for k in ("distance", "bearing") if k in self.model_fields_set]
            if given:
                raise ValueError(
                    f"a source is placed by 'at' or by distance and bearing, not both (also gave {given[0]})"
                )
        return self

    @property
    def finite(self) -> bool:
        """Whether the source can run out (it has ``units``)."""
        return self.units is not None


class CircleArena(_Model):
    """``{circle: {radius}}``: a circular wall centred on the origin."""

    radius: Annotated[float, Field(gt=0, le=1000, description="wall radius, metres")]


class RectangleArena(_Model):
    """``{rectangle: {width, height}}``: a rectangular wall centred on the origin."""

    width: Annotated[float, Field(gt=0, le=2000, description="east-west extent, metres")]
    height: Annotated[float, Field(gt=0, le=2000, description="north-south extent, metres")]


class ArenaSpec(_Model):
    """The arena's wall: exactly one of ``circle``, ``rectangle`` or ``polygon``."""

    circle: CircleArena | None = None
    rectangle: RectangleArena | None = None
    polygon: list[BoundedPoint] | None = Field(
        default=None, min_length=3, max_length=10_000, description="the wall's corners [[x, y], ...], in order"
    )

    @model_validator(mode="after")
    def _exactly_one(self) -> ArenaSpec:
        if sum(v is not None for v in (self.circle, self.rectangle, self.polygon)) != 1:
            raise ValueError(
                "an arena is exactly one of {circle: {radius}}, {rectangle: {width, height}}, {polygon: [[x, y], ...]}"
            )
        return self

    @property
    def kind(self) -> str:
        return "circle" if self.circle is not None else "rectangle" if self.rectangle is not None else "polygon"

    def corners(self) -> list[tuple[float, float]]:
        """The wall's corners in order (rectangle and polygon arenas; a circle has none)."""
        if self.rectangle is not None:
            hw, hh = self.rectangle.width / 2.0, self.rectangle.height / 2.0
            return [(-hw, -hh), (hw, -hh), (hw, hh), (-hw, hh)]
        if self.polygon is not None:
            return [(float(x), float(y)) for x, y in self.polygon]
        return []


class CircleObstacle(_Model):
    """``{at: [x, y], radius: r}``: a round obstacle (a pillar)."""

    at: BoundedPoint
    radius: Annotated[float, Field(gt=0, le=1000, description="metres")]


class ObstacleSpec(_Model):
    """One obstacle: exactly one of ``segment`` (a wall of ``thickness``), ``polygon`` or ``circle``.

    Robots collide with obstacles and sense them (``obstacle_ahead``) as they do the arena's wall;
    with ``swarm.occlusion`` they also block messages.
    """

    segment: tuple[BoundedPoint, BoundedPoint] | None = Field(
        default=None, description="[[x, y], [x, y]]: the wall's two ends"
    )
    thickness: Annotated[float, Field(gt=0, le=100, description="a segment's thickness, metres")] | None = None
    polygon: list[BoundedPoint] | None = Field(default=None, min_length=3, max_length=10_000,
                                               description="the obstacle's corners [[x, y], ...], in order")
    circle: CircleObstacle | None = None

    @model_validator(mode="after")
    def _exactly_one(self) -> ObstacleSpec:
        if sum(v is not None for v in (self.segment, self.polygon, self.circle)) != 1:
            raise ValueError(
                "an obstacle is exactly one of {segment: [[x, y], [x, y]], thickness: t}, {polygon: [[x, y], ...]}, "
                "{circle: {at: [x, y], radius: r}}"
            )
        if self.thickness is not None and self.segment is None:
            raise ValueError("thickness belongs to a segment obstacle")
        if self.segment is not None and self.segment[0] == self.segment[1]:
            raise ValueError("a segment's two ends are the same point")
        return self

    @property
    def kind(self) -> str:
        return "segment" if self.segment is not None else "polygon" if self.polygon is not None else "circle"

    @property
    def segment_thickness(self) -> float:
        """A segment's thickness (its default when not given)."""
        return DEFAULT_SEGMENT_THICKNESS if self.thickness is None else self.thickness


DEFAULT_SEGMENT_THICKNESS = 0.02
"""Thickness of a segment obstacle that gives none, metres: the arena wall's own."""


class WorldSpec(_Model):
    """The arena, its obstacles, the nest and the food.

    The arena is ``arena`` (circle, rectangle or polygon) or, as a shorthand for a circle,
    ``arena_radius``; giving both is an error. The default is a circle of 5 m around the origin.
    ``food`` is one source (a mapping) or a list of sources.
    """

    arena_radius: Annotated[
        float, Field(gt=0, le=1000, description="circular wall radius, metres (arena: {circle: {radius}} for short)")
    ] = 5.0
    arena: ArenaSpec | None = Field(
        default=None, description="{circle: {radius}}, {rectangle: {width, height}} or {polygon: [[x, y], ...]}"
    )
    obstacles: list[ObstacleSpec] = Field(
        default=[], max_length=100_000, description="walls, polygons and pillars inside the arena"
    )
    nest: NestSpec = NestSpec()
    food: FoodSpec | list[FoodSpec] = Field(default=FoodSpec(), description="one source, or a list of sources")

    @model_validator(mode="after")
    def _food_listed(self) -> WorldSpec:
        if self.arena is not None and "arena_radius" in self.model_fields_set:
            raise ValueError("give world.arena or world.arena_radius (a circle's shorthand), not both")
        if isinstance(self.food, list) and not self.food:
            raise ValueError("world.food lists no source: give at least one")
        if self.arena_kind == "circle" and not self.obstacles and self.nest.at == (0.0, 0.0):
            for k, f in enumerate(self.sources):
                if f.at is None and f.distance + f.radius > self.circle_radius:
                    where = "food" if not isinstance(self.food, list) else f"food source {k}"
                    raise ValueError(
                        f"{where} at {f.distance} m (radius {f.radius}) lies outside the arena "
                        f"(radius {self.circle_radius})"
                    )
        return self

    @property
    def circle_radius(self) -> float:
        """The circular wall's radius (``arena.circle.radius`` or ``arena_radius``); circle arenas only."""
        if self.arena is not None and self.arena.circle is not None:
            return self.arena.circle.radius
        if self.arena is not None:
            raise ValueError(f"a {self.arena.kind} arena has no radius")
        return self.arena_radius

    @property
    def sources(self) -> tuple[FoodSpec, ...]:
        """Every food source, in the scenario's order (one, for a mapping)."""
        return tuple(self.food) if isinstance(self.food, list) else (self.food,)

    @property
    def arena_kind(self) -> str:
        """``circle``, ``rectangle`` or ``polygon``."""
        return "circle" if self.arena is None else self.arena.kind

    @property
    def is_plain(self) -> bool:
        """The paper's world: a circular arena, no obstacles, the nest at the origin (today's code paths)."""
        return self.arena_kind == "circle" and not self.obstacles and self.nest.at == (0.0, 0.0)


class ScatterSpec(_Model):
    """``{at: [x, y], radius: r}``: robots placed at random in this disc, drawn from the world's seed."""

    at: BoundedPoint
    radius: Annotated[float, Field(gt=0, le=1000, description="metres")]


class StartSpec(_Model):
    """Where the robots start: a hexagonal cluster ``at`` a point with ``spacing``, or a ``scatter``.

    Omitted keys: the cluster sits on the nest with ``swarm.start_spacing``.
    """

    at: BoundedPoint | None = Field(default=None, description="the cluster's centre [x, y] (default: the nest)")
    spacing: Annotated[float, Field(gt=0, le=10, description="centre-to-centre spacing, metres")] | None = None
    scatter: ScatterSpec | None = Field(default=None, description="robots at random in a disc instead of a cluster")

    @model_validator(mode="after")
    def _one_form(self) -> StartSpec:
        if self.scatter is not None and (self.at is not None or self.spacing is not None):
            raise ValueError("a start is a cluster (at, spacing) or a scatter, not both")
        return self


MAX_ROBOTS = 100_000
"""Most robots one world may hold: ``swarmbt bench --large`` steps a world of this size (a few
steps a second, well under the memory of a laptop: docs/scaling.md)."""


class SwarmSpec(_Model):
    """The robots: how many, their bodies, motors and radios, and where they start."""

    robots: Annotated[int, Field(ge=1, le=MAX_ROBOTS, description="robots per world")] = 20
    comm_range: Annotated[float, Field(gt=0, le=1000, description="radio range, metres")] = 1.5
    body_radius: Annotated[float, Field(gt=0, le=10, description="body radius, metres")] = 0.035
    max_speed: Annotated[float, Field(gt=0, le=10, description="top forward speed, metres per step")] = 0.05
    max_turn: Annotated[
        float, Field(gt=0, le=math.pi, description="largest heading change in one step, radians")
    ] = math.pi / 4
    pullers: Annotated[int, Field(ge=0, description="robots with a compass (the sweeper's pullers)")] = 2
    message_loss: Probability = Field(default=0.0, description="chance that one message on one link is lost")
    start_spacing: Annotated[
        float, Field(gt=0, le=10, description="centre-to-centre spacing of the start cluster, metres")
    ] = 0.09
    substeps: Annotated[int, Field(ge=1, le=50, description="physics sub-steps per 1 s step")] = 2
    occlusion: bool = Field(
        default=False, description="a message is heard only along a straight line that crosses no obstacle or wall"
    )
    start: StartSpec | None = Field(default=None, description="{at: [x, y], spacing: s} or {scatter: {at, radius}}")
    roles: tuple[Name, ...] = Field(default=("walker", "beacon"), min_length=1, max_length=16)
    initial_role: Name = "walker"

    @property
    def spacing(self) -> float:
        """The start cluster's spacing: ``start.spacing`` if given, else ``start_spacing``."""
        if self.start is not None and self.start.spacing is not None:
            return self.start.spacing
        return self.start_spacing

    @model_validator(mode="after")
    def _consistent(self) -> SwarmSpec:
        if self.start is not None and self.start.spacing is not None and "start_spacing" in self.model_fields_set:
            raise ValueError("give swarm.start.spacing or swarm.start_spacing, not both")
        if self.pullers > self.robots:
            raise ValueError(f"pullers ({self.pullers}) cannot exceed robots ({self.robots})")
        if len(set(self.roles)) != len(self.roles):
            raise ValueError("roles must be distinct")
        if self.initial_role not in self.roles:
            raise ValueError(f"initial_role '{self.initial_role}' is not one of roles {list(self.roles)}")
        if self.max_speed >= 2 * self.body_radius * self.substeps:
            raise ValueError(
                f"max_speed {self.max_speed} m/step with {self.substeps} substeps could tunnel through a "
                f"robot of radius {self.body_radius}: raise substeps"
            )
        return self


Relay = Name | list[Name]


class GradientSpec(_Model):
    """A hop-count gradient: 1 at a source, else 1 + the least non-zero value heard from relays.

    ``source`` names predicates on the robot's own senses (``at_nest``, ``at_food``, ``carrying``,
    ``is_<role>``, ``hears_<role>``, ``puller``); any true makes the robot a source. Only robots
    whose role is in ``relay`` (or every robot, for ``all``) broadcast their value.
    """

    source: Name | list[Name]
    relay: Relay = "all"
    max_hops: Annotated[int, Field(ge=1, le=1000, description="values above this fall to 0")] = 40
    sources_relay_only: bool = Field(
        default=True, description="only relays can be sources (the paper: 'any beacon next to the nest')"
    )


class FloodSpec(_Model):
    """A one-shot command: raised by an ``emit_flood`` node, spread one hop per step by relays."""

    relay: Relay = "all"


class SignalSpec(_Model):
    """Exactly one of ``gradient`` or ``flood``."""

    gradient: GradientSpec | None = None
    flood: FloodSpec | None = None

    @model_validator(mode="after")
    def _exactly_one(self) -> SignalSpec:
        if (self.gradient is None) == (self.flood is None):
            raise ValueError("a signal is exactly one of {gradient: {...}} or {flood: {...}}")
        return self

    @property
    def kind(self) -> str:
        return "gradient" if self.gradient is not None else "flood"


class Condition(_Model):
    """A switch condition on the robot's own blackboard.

    Forms: ``{signal: S, zero_for: K}``, ``{signal: S, nonzero_for: K}``, ``{signal: S, above: V}``,
    ``{signal: S, below: V}``, ``{flood: F}``, ``{in_phase_for: K}``, ``{all: [...]}``,
    ``{any: [...]}``, ``{not: {...}}``.
    """

    model_config = ConfigDict(extra="forbid", frozen=True, strict=True, allow_inf_nan=False,
                              populate_by_name=True)

    signal: Name | None = None
    zero_for: Annotated[int, Field(ge=1)] | None = None
    nonzero_for: Annotated[int, Field(ge=1)] | None = None
    above: float | None = None
    below: float | None = None
    flood: Name | None = None
    in_phase_for: Annotated[int, Field(ge=0)] | None = None
    all_: list[Condition] | None = Field(default=None, alias="all")
    any_: list[Condition] | None = Field(default=None, alias="any")
    not_: Condition | None = Field(default=None, alias="not")

    @model_validator(mode="after")
    def _one_form(self) -> Condition:
        tests = [k for k in ("zero_for", "nonzero_for", "above", "below") if getattr(self, k) is not None]
        forms = sum(
            [
                self.signal is not None,
                self.flood is not None,
                self.in_phase_for is not None,
                self.all_ is not None,
                self.any_ is not None,
                self.not_ is not None,
            ]
        )
        if forms != 1:
            raise ValueError(
                "a condition has exactly one of signal, flood, in_phase_for, all, any, not"
            )
        if self.signal is not None and len(tests) != 1:
            raise ValueError("a signal condition has exactly one of zero_for, nonzero_for, above, below")
        if self.signal is None and tests:
            raise ValueError(f"{tests[0]} needs a signal")
        return self


class SwitchRule(_Model):
    """Move this robot to phase ``to`` when ``when`` holds on its own blackboard."""

    to: Name
    when: Condition


ParamSetting = bool | int | float | str


class TreeRef(_Model):
    """``{name: TREE, with: {PARAM: VALUE}}``: a tree with some of the parameters it declares set.

    Which parameters a tree has, and their types, is known only once the tree is read, so the
    checks (:mod:`swarmbt.scenario.checks`) validate ``with`` against the tree's declarations.
    """

    model_config = ConfigDict(extra="forbid", frozen=True, strict=True, allow_inf_nan=False,
                              populate_by_name=True)

    name: Name
    with_: dict[Name, ParamSetting] = Field(
        default={}, alias="with", description="values for parameters the tree declares (swarmbt trees lists them)"
    )


def tree_key(name: str, settings: dict[str, Any]) -> str:
    """The name a phase's tree goes by in a loaded scenario: ``sweeper``, or with parameters set,
    ``sweeper(spring_a=3.0)``.

    It keys the parsed trees; the tree's random streams are named by the plain name alone
    (``<name>/<position>``, :func:`swarmbt.bt.leaves.leaf_stream`), so a tree with other parameter
    values draws the same numbers at each place, and a tree with none set (or only defaults: the
    loader drops those) is exactly the plain one.
    """
    if not settings:
        return name
    shown = ", ".join(f"{k}={json.dumps(settings[k])}" for k in sorted(settings))
    return f"{name}({shown})"


class PhaseSpec(_Model):
    """One algorithm of the colony-level state machine: a tree and the rules that leave it."""

    tree_ref: Name | TreeRef = Field(
        alias="tree", description="a tree name, or {name: TREE, with: {PARAM: VALUE}}"
    )
    switch: list[SwitchRule] = []
    description: str = ""

    @property
    def tree_name(self) -> str:
        """The name of the tree this phase runs (inline ``trees:`` first, then the library)."""
        return self.tree_ref if isinstance(self.tree_ref, str) else self.tree_ref.name

    @property
    def tree_with(self) -> dict[str, Any]:
        """The parameter values this phase sets (``{}`` for a plain ``tree: NAME``)."""
        return {} if isinstance(self.tree_ref, str) else dict(self.tree_ref.with_)

    @property
    def tree(self) -> str:
        """The key of this phase's tree in :attr:`LoadedScenario.trees` (see :func:`tree_key`)."""
        return tree_key(self.tree_name, self.tree_with)


class PhasesSpec(BaseModel):
    """``initial`` names the starting phase; every other key is a phase."""

    model_config = ConfigDict(extra="allow", frozen=True, strict=True, allow_inf_nan=False)
    __pydantic_extra__: dict[str, PhaseSpec] = Field(init=False)

    initial: Name

    @property
    def phases(self) -> dict[str, PhaseSpec]:
        return dict(self.__pydantic_extra__ or {})

    @model_validator(mode="after")
    def _initial_exists(self) -> PhasesSpec:
        if not self.__pydantic_extra__:
            raise ValueError("declare at least one phase besides 'initial'")
        return self


class StopSpec(_Model):
    """When a world may stop before the step cap (``steps``): the first rule that holds stops it."""

    after_found: Annotated[int, Field(ge=0)] | None = Field(
        default=None, description="stop a world this many steps after food was first found"
    )
    returned: Annotated[int, Field(ge=1)] | None = Field(
        default=None, description="stop a world once this many food units are home"
    )
    food_gone: bool | None = Field(default=None, description="stop a world once every finite source is empty")
    quiet_for: Annotated[int, Field(ge=1)] | None = Field(
        default=None, description="stop a world once no robot has changed role or phase for this many steps"
    )

    def rules(self) -> list[str]:
        """The names of the rules given, in the order above."""
        names = ("after_found", "returned", "food_gone", "quiet_for")
        # not `in (None, False)`: 0 == False, and after_found: 0 is a rule
        return [k for k in names if getattr(self, k) is not None and getattr(self, k) is not False]


_WHO = ("fraction", "role", "robots")
_WHEN = ("at", "hazard", "from", "until")


class FaultSpec(_Model):
    """One entry of ``faults:``: a mode, who it strikes and when.

    Who (robot modes only): ``fraction`` of the robots, or of those holding ``role`` at the step
    the fault strikes, or the named ``robots``; every robot when none is given. When: ``at`` a step
    (for good), ``hazard`` per robot per step (for good once struck; ``from``/``until`` bound when
    it may strike), or a window ``from`` … ``until`` (the fault holds at steps ``from`` ≤ t <
    ``until``, and ``until`` may be left open). The robots a fraction strikes are drawn from the
    world's seed (:mod:`swarmbt.world.faults`).
    """

    model_config = ConfigDict(extra="forbid", frozen=True, strict=True, allow_inf_nan=False,
                              populate_by_name=True)

    mode: Literal["complete", "motor", "radio", "sensors", "message_loss", "noise"] = Field(
        description="complete, motor, radio, sensors (chosen robots); message_loss, noise (every link)"
    )
    fraction: Annotated[float, Field(ge=0, le=1)] | None = Field(
        default=None, description="share of the robots (or of the role's robots) struck, 0..1; round(fraction × count)"
    )
    role: Name | None = Field(default=None, description="strike robots holding this role at the step it strikes")
    robots: list[Annotated[int, Field(ge=0)]] | None = Field(
        default=None, min_length=1, description="strike these robots (indices within the world)"
    )
    at: Annotated[int, Field(ge=0, le=10_000_000)] | None = Field(
        default=None, description="the step the fault strikes; it holds for the rest of the run"
    )
    hazard: Annotated[float, Field(ge=0, le=1)] | None = Field(
        default=None, description="chance per robot per step of being struck (for good)"
    )
    from_: Annotated[int, Field(ge=0, le=10_000_000)] | None = Field(
        default=None, alias="from", description="first step of the fault's window"
    )
    until: Annotated[int, Field(ge=1, le=10_000_000)] | None = Field(
        default=None, description="the step the window ends (the fault no longer holds at it)"
    )
    p: Annotated[float, Field(ge=0, le=1)] | None = Field(
        default=None, description="message_loss: chance that a message on a link is lost, 0..1"
    )
    range_sd: Annotated[float, Field(ge=0, le=1000)] | None = Field(
        default=None, alias="range", description="noise: standard deviation of a heard range, metres"
    )
    bearing_sd: Annotated[float, Field(ge=0, le=10)] | None = Field(
        default=None, alias="bearing", description="noise: standard deviation of a heard bearing, radians"
    )

    @model_validator(mode="after")
    def _consistent(self) -> FaultSpec:
        mode = self.mode
        if self.misplaced():
            return self  # reported at the key itself by the checks (swarmbt.scenario.checks)
        if mode in LINK_FAULTS:
            if mode == "message_loss" and self.p is None:
                raise ValueError("mode message_loss needs p, the chance that a message is lost")
            if mode == "noise" and self.range_sd is None and self.bearing_sd is None:
                raise ValueError("mode noise needs range or bearing (standard deviations: metres, radians)")
        else:
            if self.robots is not None and (self.fraction is not None or self.role is not None):
                raise ValueError("name the robots, or give a fraction (of a role), not both")
            if self.robots is not None and len(set(self.robots)) != len(self.robots):
                raise ValueError("robots lists a robot twice")
            whens = [k for k in ("at", "hazard") if self._value(k) is not None]
            if len(whens) > 1:
                raise ValueError("a fault strikes at a step or with a hazard, not both")
            if self.hazard is not None and self.role is not None and self.fraction is not None:
                raise ValueError(
                    "with a hazard, role names who is at risk at each step; a fraction of a role does not apply"
                )
            if self.at is not None and (self.from_ is not None or self.until is not None):
                raise ValueError("'at' strikes for good; a window is written from/until instead")
            if not whens and self.from_ is None and self.until is None:
                raise ValueError(f"mode {mode} needs a time: at, hazard, or from/until")
        if self.from_ is not None and self.until is not None and self.until <= self.from_:
            raise ValueError(f"until ({self.until}) must come after from ({self.from_})")
        return self

    def misplaced(self) -> list[tuple[str, str]]:
        """The keys given that do not apply to this mode, each with the reason (empty if none)."""
        given = [k for k in (*_WHO, *_WHEN, "p", "range", "bearing") if self._value(k) is not None]
        if self.mode in LINK_FAULTS:
            own = ["p"] if self.mode == "message_loss" else ["range", "bearing"]
            why = f"mode {self.mode} strikes every link over a window (its keys: {', '.join([*own, 'from', 'until'])})"
            return [(k, why) for k in given if k not in (*own, "from", "until")]
        why = f"it is a key of {'message_loss' if 'p' in given else 'noise'}, not of mode {self.mode}"
        return [(k, why) for k in given if k in ("p", "range", "bearing")]

    def _value(self, key: str) -> Any:
        return getattr(self, {"from": "from_", "range": "range_sd", "bearing": "bearing_sd"}.get(key, key))

    @property
    def start(self) -> int:
        """The first step the fault may hold (steps count from 1)."""
        first = self.at if self.at is not None else (self.from_ or 0)
        return max(first, 1)

    def holds(self, step: int) -> bool:
        """Whether ``step`` lies in the fault's window (for a hazard: when it may strike)."""
        return self.start <= step and (self.until is None or step < self.until)


class Scenario(_Model):
    """A whole scenario: the world, the swarm, its signals, its phases and its trees."""

    name: Name
    description: str = ""
    extends: str | None = None
    seed: Annotated[int, Field(ge=0, lt=2**48)] = 0
    steps: Annotated[int, Field(ge=1, le=10_000_000, description="step cap (1 step = 1 s)")] = 40_000
    stop: StopSpec = StopSpec()
    world: WorldSpec = WorldSpec()
    swarm: SwarmSpec = SwarmSpec()
    signals: dict[Name, SignalSpec] = {}
    phases: PhasesSpec
    trees: dict[Name, Any] = {}
    faults: list[FaultSpec] = Field(
        default=[], description="robots and links that fail during a run (docs/scenario-format.md#faults)"
    )


def json_schema() -> dict[str, Any]:
    """The JSON Schema of the scenario format (what ``swarmbt schema`` prints)."""
    schema = Scenario.model_json_schema(by_alias=True)
    schema["$schema"] = "https://json-schema.org/draft/2020-12/schema"
    schema["title"] = "swarmbt scenario"
    # An editor checks a file on its own, but only the document merged from its `extends` chain
    # must be whole: a file that extends another need not repeat `name` or `phases`, and an include
    # (scenarios/include/paper.yaml), which has no name, is a fragment of one. So a file needs
    # `phases` only when it names a scenario and extends nothing; `swarmbt validate` checks the
    # merged document.
    schema.pop("required", None)
    schema["if"] = {"required": ["name"], "not": {"required": ["extends"]}}
    schema["then"] = {"required": ["phases"]}
    schema["description"] = (
        "A swarmbt scenario file. A file with a name and no `extends` needs `phases`; a file that "
        "extends another, or a fragment without a name, need not repeat them (swarmbt validate "
        "checks the merged document)."
    )
    return schema
