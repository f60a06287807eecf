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

import contextlib
import functools
import os
import threading
from collections.abc import Callable, Iterator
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


def flat_f64(a: Any) -> Any:
    """``a`` as a flat, contiguous float64 array (no copy where it already is one): the form a
    compiled loop takes its per-robot inputs in."""
    import numpy as np

    return np.ascontiguousarray(a, dtype=np.float64).reshape(-1)


_local = threading.local()


def use_reference() -> bool:
    """Whether kernels called now run their plain references: :data:`MODE` is ``reference``, or the
    calling thread is inside :func:`reference_kernels`."""
    return MODE == "reference" or getattr(_local, "depth", 0) > 0


@contextlib.contextmanager
def reference_kernels() -> Iterator[None]:
    """Run every kernel called inside this block (on this thread) as its plain reference.

    The py_trees executor ticks its trees inside it: the oracle runs the per-robot code a reader
    checks, the batched executor the compiled twins, and the tests that the two executors agree
    hold the twins to the references on whole scenarios too.
    """
    _local.depth = getattr(_local, "depth", 0) + 1
    try:
        yield
    finally:
        _local.depth -= 1


def choose(reference: F, twin: F) -> F:
    """The public kernel: ``twin``, or ``reference`` where :func:`use_reference` says so.

    A kernel module ends with ``name = choose(name_reference, _name_compiled)``; the reference
    stays importable under its own name, for tests and for readers. With ``SWARMBT_KERNELS=reference``
    the reference itself is returned; otherwise a small dispatcher that asks :func:`use_reference`
    at each call (a thread-local read).
    """
    if MODE == "reference":
        return reference

    @functools.wraps(reference)
    def kernel(*args: Any, **kwargs: Any) -> Any:
        if getattr(_local, "depth", 0) > 0:
            return reference(*args, **kwargs)
        return twin(*args, **kwargs)

    kernel.reference = reference  # type: ignore[attr-defined]
    kernel.twin = twin  # type: ignore[attr-defined]
    return kernel  # type: ignore[return-value]


__all__ = [
    "CHOICES", "ENV", "JIT_OPTIONS", "MODE", "choose", "compiled", "flat_f64", "reference_kernels", "use_reference",
]
