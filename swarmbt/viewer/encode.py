"""Packing a :class:`~swarmbt.viewer.record.Recording` into compact arrays for the page.

Every per-frame array is stored robot by robot (one robot's frames together), as a typed array,
zlib-compressed and base64-encoded: ``{"dtype", "shape", "delta", "data"}``. The page inflates it
with the browser's own ``DecompressionStream`` (nothing is fetched). The choices (docs/decisions.md,
"The viewer's file"):

* positions are whole numbers of ``reach / 32000`` metres in int16, where ``reach`` is how far the
  arena extends from the origin along x or y (:meth:`swarmbt.viz.scene.Scene.reach`: a circle's
  radius -- 0.16 mm in a 5 m arena -- or the largest ``|x|`` or ``|y|`` of a rectangle's or
  polygon's corners), so every position inside the arena fits with 2 % to spare; headings 256ths
  of a turn in uint8;
* integer columns are stored as differences from the robot's previous frame (``delta``): counters
  such as ``nest_gradient.zero_for`` become runs of 1 that compress to almost nothing. The
  differences wrap around in the column's own type, and so does the page's running sum;
* floating-point blackboard keys are float32 (the page shows four significant digits);
* node statuses are one byte per node (0 INVALID, 1 SUCCESS, 2 FAILURE, 3 RUNNING) over a table of
  the nodes of each phase's tree, which is stored once;
* the links heard at each frame's step are one list of robot pairs ``(a, b)``, ``a < b``, over all
  frames, frame by frame (``links.a`` differenced, as the pairs come sorted), with the number of
  pairs of each frame (``links.count``).
"""

from __future__ import annotations

import base64
import zlib
from typing import Any

import numpy as np

from swarmbt.viewer.record import Recording

POSITION_UNITS = 32000
"""Position quanta per arena radius (int16 holds ±32767)."""


def pack(values: np.ndarray, *, delta: bool = False) -> dict[str, Any]:
    """One array (frames first) as the page reads it: robot-major, optionally differenced, compressed."""
    arr = np.ascontiguousarray(np.moveaxis(values, 0, 1))  # (robots, frames, ...)
    if delta and arr.shape[1] > 1:
        arr = arr.copy()
        arr[:, 1:] = arr[:, 1:] - arr[:, :-1]  # wraps in the array's own type, as the page's sum does
    data = arr.astype(arr.dtype.newbyteorder("<"), copy=False).tobytes()
    return {"dtype": str(arr.dtype), "shape": list(values.shape), "delta": bool(delta),
            "data": base64.b64encode(zlib.compress(data, 9)).decode("ascii")}


def _column(values: np.ndarray) -> dict[str, Any]:
    if values.dtype == np.bool_:
        return pack(values.astype(np.uint8))
    if np.issubdtype(values.dtype, np.floating):
        return pack(values.astype(np.float32))
    if values.dtype.itemsize > 4:  # the page has no 64-bit integer arrays; blackboard integers are small
        return pack(values.astype(np.int32), delta=True)
    return pack(values, delta=True)


def _quanta(values: np.ndarray, unit: float) -> np.ndarray:
    """Positions as int16 quanta of ``unit``; a position beyond the arena's reach is held at the
    largest quantum rather than wrapped to the far side."""
    return np.clip(np.round(values / unit), -32767, 32767).astype(np.int16)


def _links(rec: Recording) -> dict[str, Any]:
    pairs = np.concatenate([np.zeros((0, 2), dtype=np.intp), *rec.links]).astype(np.int32)
    counts = np.array([len(f) for f in rec.links], dtype=np.int32)
    return {"count": pack(counts[:, None]), "a": pack(pairs[:, :1], delta=True), "b": pack(pairs[:, 1:])}


def encode(rec: Recording, *, colors: dict[str, Any]) -> dict[str, Any]:
    """The page's data document."""
    unit = rec.scene.reach() / POSITION_UNITS
    cx, cy, half = rec.scene.shown_square()
    turn = (np.mod(rec.heading, 2 * np.pi) / (2 * np.pi) * 256).round().astype(np.int64) % 256
    return {
        "format": 2,
        "scenario": rec.scenario,
        "seed": rec.seed,
        "stopped": rec.stopped,
        "world": {**rec.scene.to_json(), "shown": {"x": cx, "y": cy, "half": half},
                  "comm_range": rec.comm_range, "body_radius": rec.body_radius},
        "roles": list(rec.roles),
        "phases": list(rec.phases),
        "gradients": rec.gradients,
        "floods": rec.floods,
        "colors": colors,
        "trees": [{"name": name, "nodes": [{"name": r.name, "path": r.path, "depth": r.depth} for r in table]}
                  for name, table in zip(rec.trees, rec.tables, strict=True)],
        "robots": int(rec.x.shape[1]),
        "steps": pack(rec.steps.astype(np.int32)[:, None], delta=True),
        "position_unit": unit,
        "x": pack(_quanta(rec.x, unit), delta=True),
        "y": pack(_quanta(rec.y, unit), delta=True),
        "heading": pack(turn.astype(np.uint8), delta=True),
        "ticked": pack(rec.ticked.astype(np.int8)),
        "status": pack(rec.status),
        "links": _links(rec),
        "blackboard": {key: _column(values) for key, values in rec.blackboard.items()},
    }
