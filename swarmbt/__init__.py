"""swarmbt: behaviour trees and colony-level algorithm switching for robot-swarm foraging.

After Hoff, Wood & Nagpal, *Distributed Colony-Level Algorithm Switching for Robot Swarm Foraging*
(DARS 2010). The library never prints; the CLI (``swarmbt.cli``) is the only place that does.

For notebooks: ``swarmbt.load``, ``swarmbt.run``, ``swarmbt.series``, ``swarmbt.trace`` and
``swarmbt.open_results`` (:mod:`swarmbt.api`, docs/python-api.md). They are imported on first use, so ``import swarmbt``
(and every command's start) does not pay for NumPy, pymunk and the simulation.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from swarmbt.version import __version__

"""The release: CHANGELOG.md says what each one brought (pyproject.toml reads it from here)."""

_API = ("load", "open_results", "run", "series", "trace")

__all__ = ["__version__", *_API]

if TYPE_CHECKING:
    from swarmbt.api import load as load
    from swarmbt.api import open_results as open_results
    from swarmbt.api import run as run
    from swarmbt.api import series as series
    from swarmbt.api import trace as trace


def __getattr__(name: str) -> Any:
    """Resolve the API names (``swarmbt.run`` …) from :mod:`swarmbt.api` the first time they are used."""
    if name in _API:
        from swarmbt import api

        value = getattr(api, name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'swarmbt' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted({*globals(), *_API})
