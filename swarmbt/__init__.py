"""swarmbt: behaviour trees and colony-level algorithm switching for robot-swarm foraging.

After Hoff, Wood & Nagpal, *Distributed Colony-Level Algorithm Switching for Robot Swarm Foraging*
(DARS 2010). The library never prints; the CLI (``swarmbt.cli``) is the only place that does.
"""

from __future__ import annotations

__version__ = "0.1.0"

__all__ = ["__version__"]
