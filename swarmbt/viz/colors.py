"""The fixed colours of every picture: one table, so that legends, docs and pixel tests agree.

The five named colours are the Okabe-Ito palette's, which stay distinct under the common forms
of colour blindness. Colours are fixed per *name*, not per position in a scenario's list, so a
beacon is the same blue in every picture of every scenario. Names the tables do not know (a
scenario's own roles or phases) take the next colour of :data:`EXTRA` in the order the scenario
lists them. Role and phase colours never coincide, because colouring by phase draws the role as
a ring in its role colour around a core in its phase colour.

This module is pure Python: importing it never imports matplotlib.
"""

from __future__ import annotations

from collections.abc import Sequence

ROLE_COLORS: dict[str, str] = {
    "walker": "#d55e00",  # vermillion
    "beacon": "#0072b2",  # blue
}
"""Fill colour of a robot by role (``--color-by role``, the default)."""

PHASE_COLORS: dict[str, str] = {
    "gradient": "#009e73",  # bluish green
    "sweeper": "#cc79a7",  # reddish purple
    "random_walk": "#56b4e9",  # sky blue
}
"""Fill colour of a robot by colony-level phase (``--color-by phase``)."""

EXTRA: tuple[str, ...] = ("#8c510a", "#01665e", "#b2182b", "#4d9221", "#542788", "#bf812d", "#35978f")
"""Colours for role or phase names not in the tables above, in the scenario's order: unknown roles
take them from the front, unknown phases from the back, so the two differ unless a scenario
invents more than seven names."""

WALL = "#262626"
OUTSIDE = "#e6e6e6"
ARENA = "#ffffff"
NEST = "#bdbdbd"
NEST_EDGE = "#636363"
FOOD = "#fec44f"
FOOD_EDGE = "#cc8400"
LINK = "#8fb8de"
OBSTACLE = "#737373"
"""Fill of an obstacle (its edge is the wall's colour)."""
PULLER = "#000000"
ROBOT_EDGE = "#303030"
HEADING = "#1a1a1a"
CARRY = FOOD
LABEL = "#000000"
CONTOUR_CMAP = "YlGnBu_r"
"""Colormap of ``--contours`` (low hop counts dark, far ones light)."""


def _palette(names: Sequence[str], table: dict[str, str], extra: Sequence[str]) -> dict[str, str]:
    out: dict[str, str] = {}
    unknown = 0
    for name in names:
        if name in table:
            out[name] = table[name]
        else:
            out[name] = extra[unknown % len(extra)]
            unknown += 1
    return out


def role_palette(roles: Sequence[str]) -> dict[str, str]:
    """The colour of each of a scenario's roles (its ``swarm.roles``)."""
    return _palette(roles, ROLE_COLORS, EXTRA)


def phase_palette(phases: Sequence[str]) -> dict[str, str]:
    """The colour of each of a scenario's phases, in the order the phase machine numbers them."""
    return _palette(phases, PHASE_COLORS, EXTRA[::-1])


def hex_to_rgb(color: str) -> tuple[int, int, int]:
    """``"#2166ac"`` -> ``(33, 102, 172)``."""
    value = color.lstrip("#")
    return int(value[0:2], 16), int(value[2:4], 16), int(value[4:6], 16)


def fixed_colors() -> list[str]:
    """Every colour a picture draws on purpose (kept exact when a GIF palette is built)."""
    named = [*ROLE_COLORS.values(), *PHASE_COLORS.values(), *EXTRA]
    named += [WALL, OUTSIDE, ARENA, NEST, NEST_EDGE, FOOD, FOOD_EDGE, LINK, OBSTACLE, PULLER, ROBOT_EDGE, HEADING]
    return list(dict.fromkeys(named))
