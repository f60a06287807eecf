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

MODEL_VERSION = 3
"""Version 3: an adaptive puller gives up only while it hears no food gradient (the paper's "still
has not found food"); none of the golden worlds gives up, so their digests did not move, but long
adaptive runs that gave up beside food do. Version 2: every sum over the pairs a robot heard is the
left fold of its terms in sender order (version 1, swarmbt 0.2.0, added them in the dense
matrices' pairwise order)."""

GOLDEN_FINGERPRINT = "e5fe8cc887e1be75629708d88ca1448567e3f4dc3954236d1f1af8de683340af"
""":func:`swarmbt.golden.fingerprint` of the golden digests that :data:`MODEL_VERSION` gives."""

__all__ = ["GOLDEN_FINGERPRINT", "MODEL_VERSION"]
