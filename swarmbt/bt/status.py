"""Tick statuses as small integers, one per robot.

The codes are chosen so that ``py_trees.common.Status`` converts by table lookup; a batched node
returns an ``int8`` array of these codes, one per robot it was ticked for.
"""

from __future__ import annotations

import numpy as np
import py_trees
from numpy.typing import NDArray

INVALID = np.int8(0)
SUCCESS = np.int8(1)
FAILURE = np.int8(2)
RUNNING = np.int8(3)

NAMES = {0: "INVALID", 1: "SUCCESS", 2: "FAILURE", 3: "RUNNING"}

TO_PY_TREES = {
    0: py_trees.common.Status.INVALID,
    1: py_trees.common.Status.SUCCESS,
    2: py_trees.common.Status.FAILURE,
    3: py_trees.common.Status.RUNNING,
}
FROM_PY_TREES = {v: k for k, v in TO_PY_TREES.items()}


def from_bool(ok: np.ndarray) -> np.ndarray:
    """SUCCESS where ``ok`` is true, FAILURE elsewhere (how conditions report)."""
    return np.where(ok, SUCCESS, FAILURE).astype(np.int8)


def verdict(ok: np.ndarray) -> NDArray[np.int8]:
    """SUCCESS where ``ok`` is true, FAILURE elsewhere: :func:`from_bool` in one NumPy call (what a
    condition's ``update`` returns)."""
    if ok.dtype != np.bool_:
        ok = ok.astype(bool)
    return np.subtract(FAILURE, ok, dtype=np.int8)


def constant(code: np.int8, m: int) -> NDArray[np.int8]:
    """A fresh int8 array of ``m`` copies of the status ``code`` (an action that always succeeds)."""
    out = np.empty(m, dtype=np.int8)
    out.fill(code)
    return out
