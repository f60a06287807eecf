"""Which model computed a result: a number that moves with every change of trajectories.

A world's result depends on its scenario, its seed and the model: the simulation's arithmetic, its
nodes and their defaults. When a change of the code changes what worlds do (the golden digests of
``tests/golden/digests.json`` change), results made before it and after it must not be mixed:
a resumed sweep would report a table half of one model and half of the other. So every run's
provenance carries :data:`MODEL_VERSION`, every results database records the version that made it,
and ``swarmbt sweep`` refuses to add runs of another model to it
(:meth:`swarmbt.experiments.store.ResultsStore.open`).

``GOLDEN_FINGERPRINT`` ties the number to the reference worlds: it is
:func:`swarmbt.golden.fingerprint` of the golden digests this version gives, and a test fails when
they no longer match. When the digests change, bump :data:`MODEL_VERSION` if any existing entry's
digest changed (trajectories moved), and in every case record the new fingerprint (added entries
alone change it, not the model): ``python scripts/make_golden.py`` prints both.
"""

from __future__ import annotations

MODEL_VERSION = 1
"""The model of swarmbt 0.2.0: the paper's algorithms with this round's worlds, food and floods."""

GOLDEN_FINGERPRINT = "fed85287835186993249cc14fa6bb46fa304f196466f7880bb125c8069a098a1"
""":func:`swarmbt.golden.fingerprint` of the golden digests that :data:`MODEL_VERSION` gives."""

__all__ = ["GOLDEN_FINGERPRINT", "MODEL_VERSION"]
