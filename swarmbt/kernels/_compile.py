"""How a kernel is compiled, and the one switch that runs the plain references instead.

Every kernel in :mod:`swarmbt.kernels` is written twice: a short plain reference (NumPy or pure
Python: the version a reader checks against the paper) and a compiled twin, held equal bit for bit
by property tests. This module is the only place that talks to the compiler, so the rules that keep
results the same on every CPU are stated once:

* no ``fastmath`` (so no reassociation, no contraction of a multiply and an add into one FMA, no
  approximate reciprocals), ``error_model="numpy"`` (a division by zero gives inf or NaN, as NumPy
  does, rather than raising);
* no ``parallel`` and no threaded reductions: a kernel adds in the order its loop is written;
* no transcendental calls from the compiler's math library (and so no SVML): angles use the
  compiled portable math, :mod:`swarmbt.kernels.pmath`, built from IEEE basic operations only.

Compiled code is cached on disk (``cache=True``), so pool and Dask workers load a kernel instead of
compiling it again. Numba writes the cache into ``$NUMBA_CACHE_DIR`` whenever that is set; else
beside the source (the package's ``__pycache__``), and where that cannot be written (a read-only
install) in the user's cache directory, ``$XDG_CACHE_HOME/numba`` (``~/.cache/numba`` by default).
``tests/kernels/test_kernel_cache.py`` checks the fallback from a read-only copy of the package.

``SWARMBT_KERNELS=reference`` in the environment, read once at import, makes every public kernel
its plain reference: for debugging (a breakpoint inside a kernel, a traceback into NumPy) and for
the tests that hold the two versions equal. The results are the same bits either way; only the
speed differs.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from typing import Any, TypeVar

F = TypeVar("F", bound=Callable[..., Any])

ENV = "SWARMBT_KERNELS"
"""The environment variable that chooses the kernels: ``compiled`` (the default) or ``reference``."""

CHOICES = ("compiled", "reference")


def _choice() -> str:
    value = os.environ.get(ENV, "compiled").strip().lower() or "compiled"
    if value not in CHOICES:
        raise RuntimeError(f"{ENV}={value!r}: expected one of {', '.join(CHOICES)}")
    return value


MODE = _choice()
"""Which version the public names of :mod:`swarmbt.kernels` are bound to, for this process."""

JIT_OPTIONS: dict[str, Any] = {
    "nopython": True,
    "cache": True,
    "fastmath": False,
    "error_model": "numpy",
    "nogil": True,
    "boundscheck": False,
}
"""The options every compiled kernel is built with (see the module docstring for why)."""


def compiled(function: F) -> F:
    """Compile ``function`` with :data:`JIT_OPTIONS` (lazily: on its first call, or from the cache).

    Use it for a kernel's compiled twin and for the compiled helpers it calls. The undecorated
    Python function stays reachable as ``.py_func``.
    """
    import numba

    return numba.jit(**JIT_OPTIONS)(function)


def choose(reference: F, twin: F) -> F:
    """The version of a kernel this process runs: ``twin`` unless :data:`MODE` is ``reference``.

    A kernel module ends with ``name = choose(name_reference, _name_compiled)``; the reference
    stays importable under its own name, for tests and for readers.
    """
    return reference if MODE == "reference" else twin


__all__ = ["CHOICES", "ENV", "JIT_OPTIONS", "MODE", "choose", "compiled"]
