"""Compiled kernels behind a public API: the per-pair and per-robot arithmetic every node shares.

Each kernel has a short plain reference (``<name>_reference``, NumPy or pure Python) and a compiled
twin, equal bit for bit (property tests hold them so, empty and single-robot worlds included). The
public name is the compiled twin unless ``SWARMBT_KERNELS=reference`` is set in the environment;
:mod:`swarmbt.kernels._compile` states the compiler's rules that keep the bits the same on every CPU.

A node author calls these instead of writing loops over pairs; ``docs/behaviors.md`` shows how to
write and compile a kernel of one's own with the same rules.
"""

from __future__ import annotations

from swarmbt.kernels._compile import ENV, MODE, choose, compiled, reference_kernels, use_reference
from swarmbt.kernels.clock import clock_force
from swarmbt.kernels.reductions import segment_any, segment_counts, segment_min, segment_sums
from swarmbt.kernels.search import neighbour_pairs
from swarmbt.kernels.springs import spring_sums, spring_terms
from swarmbt.kernels.steering import steer

__all__ = [
    "ENV",
    "MODE",
    "choose",
    "clock_force",
    "compiled",
    "neighbour_pairs",
    "reference_kernels",
    "segment_any",
    "segment_counts",
    "segment_min",
    "segment_sums",
    "spring_sums",
    "spring_terms",
    "steer",
    "use_reference",
]
