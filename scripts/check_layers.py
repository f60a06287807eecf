"""Check the layer contracts in pyproject.toml's `[tool.importlinter]` over the whole installed `swarmbt`.

Run by `.ci/run` and by tests/test_layers.py:

    python scripts/check_layers.py          # exit 0 when every contract holds

Why not plain `lint-imports`: two of swarmbt's packages live outside `swarmbt/` in the source tree
(`swarmbt.behaviors` is `behaviors/` and `swarmbt.cli` is `cli/`, per `package-dir` in pyproject.toml).
import-linter finds modules by walking the package's directory, so from the source tree it would not
see them. This script lays out the package as it is installed -- a temporary `swarmbt/` of symbolic
links to the real files, with `behaviors` and `cli` inside it -- and runs import-linter there, with
the same configuration and no cache. Nothing is copied, so what is checked is the working tree.

Extra arguments go to import-linter (e.g. `--contract layers`, `--verbose`).
"""

from __future__ import annotations

import os
import sys
import tempfile
import tomllib
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
PYPROJECT = REPO / "pyproject.toml"


def package_dirs() -> dict[str, Path]:
    """The installed package name → source directory map, from pyproject.toml's `package-dir`."""
    setuptools = tomllib.loads(PYPROJECT.read_text())["tool"]["setuptools"]
    return {name: REPO / where for name, where in setuptools["package-dir"].items()}


def _link_entries(source: Path, into: Path) -> None:
    into.mkdir()
    for entry in source.iterdir():
        if entry.name != "__pycache__":
            (into / entry.name).symlink_to(entry)


def stage(into: Path, extra: dict[str, str] | None = None) -> Path:
    """Lay out `swarmbt` as installed under `into`, as symbolic links; return `into`.

    `extra` adds modules that exist only in the staged copy, `{"bt/_probe.py": source}` (a
    subpackage and a file name): how tests/test_layers.py shows that a violation is caught.
    """
    dirs = package_dirs()
    root = into / "swarmbt"
    _link_entries(dirs["swarmbt"], root)
    for name, where in dirs.items():
        parent, _, child = name.rpartition(".")
        if parent == "swarmbt" and not (root / child).exists():
            (root / child).symlink_to(where)
    for relative, source in (extra or {}).items():
        package, _, filename = relative.rpartition("/")
        real = (root / package).resolve()
        (root / package).unlink()
        _link_entries(real, root / package)
        (root / package / filename).write_text(source)
    return into


def main(argv: list[str], extra: dict[str, str] | None = None) -> int:
    """Stage the package, then run import-linter on it with pyproject.toml's contracts."""
    with tempfile.TemporaryDirectory(prefix="swarmbt-layers-") as tmp:
        os.chdir(stage(Path(tmp), extra))
        # import-linter puts the working directory first on sys.path, so `swarmbt` is found here,
        # ahead of the editable install's finder, and is never imported (grimp only reads files).
        from importlinter.cli import lint_imports_command

        try:
            lint_imports_command.main([str(PYPROJECT), "--no-cache", *argv], standalone_mode=False)
        except SystemExit as stop:
            return int(stop.code or 0)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
