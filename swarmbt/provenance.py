"""Where a result was computed: the versions and CPU features of the process that ran the world.

A world's result depends only on its scenario and seed on one machine; across machines it may
also depend on the software that computed it and on the CPU under it. NumPy picks its SIMD
kernels at run time from the CPU features it finds (its *runtime dispatch*), on top of a baseline
compiled in, and pymunk, NumPy and Python change their arithmetic between versions now and then.
So every result records this provenance: ``swarmbt run --json`` puts it in its document, and a
sweep's results database keeps, per sweep, each distinct provenance of the workers that ran its
worlds. When two machines report different state digests for the same scenario and seed,
comparing their provenance shows what differed.

The provenance is taken in the process that runs the worlds (a pool or Dask worker, possibly on
another machine), never in the one that merely records the results. It is collected once per
process: none of it changes while a process runs.
"""

from __future__ import annotations

import functools
import hashlib
import importlib
import json
import platform
from collections.abc import Mapping
from types import ModuleType
from typing import Any

__all__ = ["describe", "fingerprint", "provenance"]

_DISPATCH_MODULES = ("numpy._core._multiarray_umath", "numpy.core._multiarray_umath")
"""Where NumPy keeps its CPU-dispatch tables: NumPy 2.x, then NumPy 1.x."""


def _numpy_dispatch() -> ModuleType | None:
    for name in _DISPATCH_MODULES:
        try:
            return importlib.import_module(name)
        except ImportError:
            continue
    return None


@functools.cache
def _collect() -> dict[str, Any]:
    import numpy
    import pymunk

    from swarmbt.model_version import MODEL_VERSION
    from swarmbt.version import __version__

    module = _numpy_dispatch()
    features: Mapping[str, bool] = getattr(module, "__cpu_features__", None) or {}
    baseline: list[Any] = list(getattr(module, "__cpu_baseline__", None) or [])
    return {
        "swarmbt": __version__,
        "python": platform.python_version(),
        "numpy": str(numpy.__version__),
        "pymunk": str(pymunk.version),
        "cpu_features": sorted(str(name) for name, on in features.items() if on),
        "machine": platform.machine(),
        "cpu_baseline": [str(name) for name in baseline],
        "model_version": MODEL_VERSION,
    }


def provenance() -> dict[str, Any]:
    """This process's provenance: a new dict each call, so callers may keep or change it.

    ``swarmbt``, ``python``, ``numpy``, ``pymunk``: version strings. ``cpu_features``: the optional
    CPU features NumPy's runtime dispatch found enabled here, sorted (empty if this NumPy does not
    say). ``machine``: ``platform.machine()``. ``cpu_baseline``: the features NumPy was compiled
    to assume. ``model_version``: the model that computes trajectories
    (:data:`swarmbt.model_version.MODEL_VERSION`). More keys may be added; none is ever removed
    or renamed.
    """
    return {key: list(value) if isinstance(value, list) else value for key, value in _collect().items()}


def fingerprint(document: Mapping[str, Any]) -> str:
    """SHA-256 of a provenance's canonical JSON: equal exactly when the provenances are equal."""
    text = json.dumps(dict(document), sort_keys=True, separators=(",", ":"), ensure_ascii=True)
    return hashlib.sha256(text.encode("ascii")).hexdigest()


def describe(document: Mapping[str, Any]) -> str:
    """One line for people: ``swarmbt 0.1.0, Python 3.11.7, NumPy 2.4.6, pymunk 7.4.0, x86_64 [AVX ...]``."""
    features = document.get("cpu_features") or []
    parts = [
        f"swarmbt {document.get('swarmbt', '?')}",
        f"Python {document.get('python', '?')}",
        f"NumPy {document.get('numpy', '?')}",
        f"pymunk {document.get('pymunk', '?')}",
    ]
    machine = document.get("machine") or "unknown machine"
    return f"{', '.join(parts)}, {machine} [{' '.join(features) if features else 'no CPU features reported'}]"
