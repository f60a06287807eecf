"""The layer contracts (pyproject.toml's `[tool.importlinter]`, docs/architecture.md "Layers") hold on
the working tree, and a module that breaks them is caught.

Each check runs import-linter in a child process (scripts/check_layers.py): it finds the package by
import machinery, and this process has already imported the real one.
"""

from __future__ import annotations

import subprocess
import sys
import tomllib
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]

_PROBE = """
import sys
sys.path.insert(0, {scripts!r})
import check_layers
sys.exit(check_layers.main(["--no-logo"], extra={extra!r}))
"""


def _lint(extra: dict[str, str] | None = None) -> subprocess.CompletedProcess[str]:
    code = _PROBE.format(scripts=str(REPO / "scripts"), extra=extra or {})
    return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=REPO, timeout=120)


def test_every_layer_contract_holds() -> None:
    done = _lint()
    assert done.returncode == 0, done.stdout + done.stderr
    contracts = tomllib.loads((REPO / "pyproject.toml").read_text())["tool"]["importlinter"]["contracts"]
    assert f"Contracts: {len(contracts)} kept, 0 broken." in done.stdout


def test_violations_are_caught_function_level_imports_counted_type_checking_imports_not() -> None:
    upward = (
        "from typing import TYPE_CHECKING\n"
        "if TYPE_CHECKING:\n"
        "    from swarmbt.world import physics\n"
        "def late():\n"
        "    from swarmbt import sim\n"
    )
    done = _lint({"bt/_probe.py": upward, "world/_probe.py": "from swarmbt import __version__\n"})
    assert done.returncode == 1
    assert "swarmbt.bt._probe -> swarmbt.sim (l.5)" in done.stdout  # layers (and a cycle through sim)
    assert "swarmbt.world._probe -> swarmbt (l.1)" in done.stdout  # the package's top
    assert "swarmbt.world.physics" not in done.stdout


def test_no_contract_ignores_an_import() -> None:
    """Zero cycles and zero upward imports means none is waived: no contract lists ignored imports."""
    contracts = tomllib.loads((REPO / "pyproject.toml").read_text())["tool"]["importlinter"]["contracts"]
    assert [c["id"] for c in contracts if c.get("ignored_imports")] == []
