"""Pictures of the swarm: snapshots, animations and signal views (the ``plot`` extra).

* :mod:`swarmbt.viz.snapshot` -- one world at one step as an image (:func:`render`,
  :func:`render_frame`, :func:`save_snapshot`);
* :mod:`swarmbt.viz.animate` -- the same view over time as a GIF or MP4 (:func:`save_animation`);
* :mod:`swarmbt.viz.pictures` -- simulate a scenario's world and draw it, in one call
  (:func:`snapshot_scenario`, :func:`animate_scenario`; what the CLI runs);
* :mod:`swarmbt.viz.simulate` -- stepping one world to the steps a picture shows;
* :mod:`swarmbt.viz.frame` -- what a picture shows (links, extent, caption), plain NumPy;
* :mod:`swarmbt.viz.colors` -- the fixed colour of every role, phase and object.

Importing this package (or any module in it) never imports matplotlib or pillow: they are loaded
when something is drawn, and a missing one raises :class:`swarmbt.errors.MissingExtraError`
that says ``pip install 'swarmbt[plot]'``. Nothing here prints.
"""

from __future__ import annotations

from .animate import AnimationInfo, save_animation
from .colors import PHASE_COLORS, ROLE_COLORS
from .frame import ColorBy, Extent, PictureError
from .pictures import SnapshotInfo, animate_scenario, snapshot_scenario
from .snapshot import Rendered, render, render_frame, save_snapshot

__all__ = [
    "PHASE_COLORS",
    "ROLE_COLORS",
    "AnimationInfo",
    "ColorBy",
    "Extent",
    "PictureError",
    "Rendered",
    "SnapshotInfo",
    "animate_scenario",
    "render",
    "render_frame",
    "save_animation",
    "save_snapshot",
    "snapshot_scenario",
]
