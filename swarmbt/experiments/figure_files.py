"""Writing a figure's PNG file, the one way every figure module of the report does it."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from swarmbt.errors import ResultsError

__all__ = ["save_figure"]


def save_figure(fig: Any, path: Path, dpi: int) -> Path:
    """Write matplotlib figure ``fig`` to ``path`` at ``dpi`` and return the path; a file that cannot
    be written is a :class:`~swarmbt.errors.ResultsError` naming it (bad input, not a crash)."""
    try:
        fig.savefig(path, dpi=dpi)
    except OSError as exc:
        raise ResultsError(f"{path}: cannot write: {exc.strerror or exc}") from None
    return path
