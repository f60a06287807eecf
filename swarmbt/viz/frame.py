"""What one picture shows, computed from a view: geometry, colours, counts and the caption.

Everything here is plain NumPy (no plotting library), so the decisions a picture makes -- which
robots are linked, which part of the arena is shown, how large a robot is drawn, what the
caption says -- can be tested without drawing anything.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from enum import StrEnum
from typing import Any

import numpy as np
from numpy.typing import NDArray

from swarmbt.errors import ScenarioError, did_you_mean
from swarmbt.scenario.loader import LoadedScenario
from swarmbt.scenario.model import Scenario

from .scene import scene_of

BEACON = "beacon"
"""The role whose radio links are drawn (the gradient's relays)."""


class ColorBy(StrEnum):
    """What a robot's fill colour shows."""

    role = "role"
    phase = "phase"


class Extent(StrEnum):
    """How much of the world a picture shows: the whole arena, or the part the swarm uses."""

    arena = "arena"
    swarm = "swarm"


class PictureError(ScenarioError):
    """A picture was asked for something the scenario does not have (a signal) or cannot be written.

    A :class:`ScenarioError`, so the CLI reports it as bad input (exit code 2).
    """


def model_of(scenario: Scenario | LoadedScenario) -> Scenario:
    """The scenario model, whether given the model itself or a loaded scenario."""
    return scenario.model if isinstance(scenario, LoadedScenario) else scenario


@dataclass(frozen=True)
class Frame:
    """One world at one step, as a picture needs it (the global view; never shown to robots)."""

    positions: NDArray[np.float64]
    headings: NDArray[np.float64]
    food: NDArray[np.float64]
    """(sources, 2): every food source's position, as the simulation placed them; see
    :func:`swarmbt.viz.scene.source_positions` for the others."""
    role: NDArray[np.intp]
    phase: NDArray[np.intp]
    puller: NDArray[np.bool_]
    carrying: NDArray[np.bool_]
    roles: tuple[str, ...]
    phases: tuple[str, ...]
    step: int
    seed: int | None
    stopped: bool
    blackboard: Mapping[str, NDArray[Any]]
    links: NDArray[np.intp] | None = None
    """(k, 2) pairs of robots that heard each other at the step (the view's ``links``); None for a
    view without them (one made by hand), whose links are then the pairs in radio range."""

    @classmethod
    def from_view(cls, view: Mapping[str, Any], seed: int | None = None) -> Frame:
        """Build from :meth:`Simulation.world_view` (or :func:`swarmbt.viz.simulate.view_of`)."""
        bb = view["blackboard"]
        n = len(view["positions"])

        def column(key: str, dtype: Any, default: Any) -> NDArray[Any]:
            if key in bb:
                return np.asarray(bb[key]).astype(dtype)
            return np.full(n, default, dtype=dtype)

        given_seed = view.get("seed")
        links = view.get("links")
        return cls(
            positions=np.asarray(view["positions"], dtype=np.float64).reshape(n, 2),
            headings=np.asarray(view["headings"], dtype=np.float64).reshape(n),
            food=np.asarray(view.get("food_sources", view["food"]), dtype=np.float64).reshape(-1, 2),
            role=column("role", np.intp, 0),
            phase=column("phase", np.intp, 0),
            puller=column("puller", np.bool_, False),
            carrying=column("carrying", np.bool_, False),
            roles=tuple(view["roles"]),
            phases=tuple(view["phases"]),
            step=int(view["step"]),
            seed=seed if seed is not None else (None if given_seed is None else int(given_seed)),
            stopped=bool(view.get("stopped", False)),
            blackboard=bb,
            links=None if links is None else np.asarray(links, dtype=np.intp).reshape(-1, 2),
        )

    @property
    def n(self) -> int:
        return len(self.positions)

    def role_counts(self) -> dict[str, int]:
        """Robots per role, in the scenario's role order (roles with no robot included)."""
        counts = np.bincount(self.role, minlength=len(self.roles))
        return {name: int(counts[i]) for i, name in enumerate(self.roles)}

    def phase_counts(self) -> dict[str, int]:
        """Robots per phase, in the phase machine's order (phases with no robot included)."""
        counts = np.bincount(self.phase, minlength=len(self.phases))
        return {name: int(counts[i]) for i, name in enumerate(self.phases)}

    def is_role(self, name: str) -> NDArray[np.bool_]:
        """Which robots hold role ``name`` (all False when the scenario has no such role)."""
        if name not in self.roles:
            return np.zeros(self.n, dtype=bool)
        return self.role == self.roles.index(name)


def beacon_links(
    positions: NDArray[np.float64], linked: NDArray[np.bool_], comm_range: float
) -> NDArray[np.float64]:
    """Segments ``(k, 2, 2)`` between every pair of ``linked`` robots within ``comm_range``.

    These are the links a gradient relays over; each pair appears once. Radio loss is not
    shown: a link is drawn wherever the two robots are in range.
    """
    pts = positions[np.flatnonzero(linked)]
    if len(pts) < 2:
        return np.zeros((0, 2, 2), dtype=np.float64)
    i, j = np.triu_indices(len(pts), k=1)
    d = np.hypot(pts[i, 0] - pts[j, 0], pts[i, 1] - pts[j, 1])
    keep = d <= comm_range
    return np.stack([pts[i[keep]], pts[j[keep]]], axis=1)


def heard_beacon_links(
    positions: NDArray[np.float64], linked: NDArray[np.bool_], pairs: NDArray[np.intp]
) -> NDArray[np.float64]:
    """Segments ``(k, 2, 2)`` of the heard ``pairs`` (``(k, 2)`` robot indices) whose two robots
    are both ``linked``: the links a gradient was relayed over at that step."""
    keep = linked[pairs[:, 0]] & linked[pairs[:, 1]] if len(pairs) else np.zeros(0, dtype=bool)
    chosen = pairs[keep]
    return np.stack([positions[chosen[:, 0]], positions[chosen[:, 1]]], axis=1).reshape(-1, 2, 2)


def drawn_links(frame: Frame, comm_range: float) -> NDArray[np.float64]:
    """The beacon links a picture draws: the heard ones when the view says which were heard, else
    every beacon pair within ``comm_range``."""
    beacon = frame.is_role(BEACON)
    if frame.links is not None:
        return heard_beacon_links(frame.positions, beacon, frame.links)
    return beacon_links(frame.positions, beacon, comm_range)


@dataclass(frozen=True)
class Bounds:
    """The square of the world a picture shows, in metres."""

    cx: float
    cy: float
    half: float

    @property
    def xlim(self) -> tuple[float, float]:
        return self.cx - self.half, self.cx + self.half

    @property
    def ylim(self) -> tuple[float, float]:
        return self.cy - self.half, self.cy + self.half


MIN_HALF_SPAN = 0.5
"""The smallest half-width (m) a ``swarm`` extent zooms to (a start cluster is tiny)."""


def bounds_for(frames: Sequence[Frame], scenario: Scenario, extent: Extent | str) -> Bounds:
    """The square shown: the arena's bounding box (wall included), or the box around every robot,
    the nest and the food sources over all ``frames`` (one box for a whole animation, so it does
    not jump)."""
    first = frames[0].food if frames else np.zeros((0, 2))
    whole = Bounds(*scene_of(scenario.world, first).shown_square())
    if Extent(extent) is Extent.arena or not frames:
        return whole
    reach = 2.0 * scenario.swarm.body_radius
    nx, ny, nr = scene_of(scenario.world, first).nest
    lo = np.array([nx - nr, ny - nr])
    hi = np.array([nx + nr, ny + nr])
    for frame in frames:
        for source in scene_of(scenario.world, frame.food).sources:
            lo = np.minimum(lo, [source.x - source.radius, source.y - source.radius])
            hi = np.maximum(hi, [source.x + source.radius, source.y + source.radius])
        if frame.n:
            lo = np.minimum(lo, frame.positions.min(axis=0) - reach)
            hi = np.maximum(hi, frame.positions.max(axis=0) + reach)
    half = max(float((hi - lo).max()) / 2.0 * 1.1, MIN_HALF_SPAN)
    if half >= whole.half:
        return whole
    cx, cy = (lo + hi) / 2.0
    return Bounds(float(cx), float(cy), half)


def check_signal(name: str | None, keys: Sequence[str] | Mapping[str, Any]) -> None:
    """Raise :class:`PictureError` unless ``name`` is a numeric blackboard key of the world."""
    if name is None:
        return
    available = list(keys)
    if name not in available:
        shown = ", ".join(sorted(available))
        raise PictureError(
            f"--signal {name}: no blackboard key '{name}' in this scenario (keys: {shown})",
            hint=did_you_mean(name, available),
        )


def is_gradient(scenario: Scenario, name: str) -> bool:
    """Whether ``name`` is a gradient signal (its value 0 means "unknown", not a distance)."""
    spec = scenario.signals.get(name)
    return spec is not None and spec.kind == "gradient"


def format_value(value: Any) -> str:
    """A signal value as a short label: integers and flags as integers, floats to 2 digits."""
    if isinstance(value, bool | np.bool_):
        return "1" if value else "0"
    if isinstance(value, int | np.integer):
        return str(int(value))
    return f"{float(value):.2g}"


def _counts(counts: Mapping[str, int]) -> str:
    return " · ".join(f"{name} {count}" for name, count in counts.items())


def caption(
    frame: Frame, scenario: Scenario, *, signal: str | None = None, contours: bool = False
) -> list[str]:
    """The caption's lines: scenario, seed and step; robots per role; robots per phase; the signal."""
    head = f"{scenario.name} · seed {'?' if frame.seed is None else frame.seed} · step {frame.step}"
    if frame.stopped:
        head += " (world stopped: stop.after_found steps after the food was found)"
    lines = [
        head,
        f"roles: {_counts(frame.role_counts())}   pullers {int(frame.puller.sum())}"
        f"   carrying food {int(frame.carrying.sum())}",
        f"phases: {_counts(frame.phase_counts())}",
    ]
    if signal is not None:
        how = "value labels + contours" if contours else "value labels"
        note = " (0 = unknown: not labelled)" if is_gradient(scenario, signal) else ""
        lines.append(f"signal: {signal} ({how}){note}")
    return lines
