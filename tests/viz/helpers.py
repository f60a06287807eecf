"""Helpers of the picture tests: views with robots placed by hand, and pixel sampling."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

SMALL = Path(__file__).parent / "small.yaml"
SPREAD = ["swarm.start_spacing=0.2"]
"""Spread the start cluster so that no two robots' discs overlap in a picture."""


def placed(
    base: dict[str, Any],
    positions: Sequence[tuple[float, float]],
    *,
    role: Sequence[int],
    phase: Sequence[int] | None = None,
    puller: Sequence[bool] | None = None,
    carrying: Sequence[bool] | None = None,
    values: dict[str, Sequence[float]] | None = None,
    step: int = 12,
) -> dict[str, Any]:
    """A copy of ``base`` with robots placed by hand (as many as ``positions``).

    The copy says nothing of which robots heard each other (no ``links``): pictures of it link the
    beacons in radio range."""
    n = len(positions)
    view = dict(base)
    view.pop("links", None)
    view["positions"] = np.asarray(positions, dtype=np.float64)
    view["headings"] = np.zeros(n)
    view["step"] = step
    bb = {key: np.zeros(n, dtype=np.asarray(col).dtype) for key, col in base["blackboard"].items()}
    bb["role"] = np.asarray(role, dtype=np.int8)
    bb["phase"] = np.asarray(phase if phase is not None else [0] * n, dtype=np.int16)
    bb["puller"] = np.asarray(puller if puller is not None else [False] * n, dtype=bool)
    bb["carrying"] = np.asarray(carrying if carrying is not None else [False] * n, dtype=bool)
    for key, vals in (values or {}).items():
        bb[key] = np.asarray(vals, dtype=base["blackboard"][key].dtype)
    view["blackboard"] = bb
    return view


def pixel(image: Any, xy: np.ndarray) -> tuple[int, int, int]:
    """The RGB of the image pixel containing image point ``xy`` (column, row)."""
    col, row = (int(np.floor(v)) for v in xy)
    rgb = image.convert("RGB").getpixel((col, row))
    return int(rgb[0]), int(rgb[1]), int(rgb[2])


def close(a: Sequence[int], b: Sequence[int], tol: int = 3) -> bool:
    return all(abs(int(x) - int(y)) <= tol for x, y in zip(a, b, strict=True))
