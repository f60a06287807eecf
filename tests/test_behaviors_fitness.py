"""The node library stays short and written on the public APIs: a fitness check of ``behaviors/``.

Every node class is at most 60 lines; a node module imports only the node API (``swarmbt.nodes``),
the kernels (``swarmbt.kernels``, whose ``pmath`` is the portable math), the neighbourhood API
(``swarmbt.neighbourhood``), NumPy, pydantic and a few standard modules -- never the world, the
simulation or the executors' internals. It keeps no scratch buffers (``threading.local``, arrays
made at import), plays no float32 tricks (``float32``, ``.view(``) and calls none of NumPy's
transcendental functions (libm's, whose last bit differs between machines: angles use the portable
math). The arithmetic and its order live in the kernels, which their own tests hold equal to
their references.

The checks read the source (AST), so they are quick; each is also shown failing on a small bad
module. The import rule is also an import-linter contract (``node-library`` in pyproject.toml).
"""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
LIBRARY = REPO / "behaviors"

MAX_CLASS_LINES = 60

ALLOWED_IMPORTS = ("swarmbt.nodes", "swarmbt.kernels", "swarmbt.neighbourhood", "numpy", "pydantic",
                   "__future__", "typing", "collections.abc")
"""Modules (and their submodules) a node module may import; ``from . import x`` (the library's
own modules) is allowed too."""

KNOWN_IMPORTS: set[tuple[str, str]] = set()
"""Imports not yet moved out of the node library's way (none left)."""

ARRAY_MAKERS = {"array", "asarray", "zeros", "ones", "empty", "full", "arange", "linspace", "zeros_like",
                "ones_like", "empty_like", "full_like"}
LIBM = {"sin", "cos", "tan", "arcsin", "arccos", "arctan", "arctan2", "hypot", "exp", "expm1", "log", "log1p",
        "log2", "log10", "power", "sinh", "cosh", "tanh", "deg2rad", "rad2deg"}


def _allowed(module: str) -> bool:
    return any(module == ok or module.startswith(ok + ".") for ok in ALLOWED_IMPORTS)


def problems(source: str, filename: str = "module.py") -> list[str]:
    """What in the node module ``source`` breaks the rules of the module docstring (empty: none)."""
    tree = ast.parse(source)
    found: list[str] = []
    for node in tree.body:
        if isinstance(node, ast.ClassDef):
            lines = (node.end_lineno or node.lineno) - node.lineno + 1
            if lines > MAX_CLASS_LINES:
                found.append(f"class {node.name} is {lines} lines (at most {MAX_CLASS_LINES})")
        elif isinstance(node, ast.Assign | ast.AnnAssign) and _makes_array(node.value):
            found.append(f"line {node.lineno}: an array made at import (a scratch buffer?)")
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            modules = [alias.name for alias in node.names]
        elif isinstance(node, ast.ImportFrom) and not node.level:
            modules = [node.module or ""]
            if node.module == "swarmbt":
                modules = [f"swarmbt.{alias.name}" for alias in node.names]
        else:
            modules = []
        for module in modules:
            if not _allowed(module) and (filename, module) not in KNOWN_IMPORTS:
                found.append(f"line {node.lineno}: imports {module}")
        if isinstance(node, ast.Attribute):
            if node.attr == "local" and isinstance(node.value, ast.Name) and node.value.id == "threading":
                found.append(f"line {node.lineno}: threading.local (a scratch buffer)")
            if node.attr == "float32":
                found.append(f"line {node.lineno}: float32")
            if node.attr == "view" and not _is_module(node.value):
                found.append(f"line {node.lineno}: .view( (reinterpreting bits)")
            if node.attr in LIBM and _is_module(node.value):
                found.append(f"line {node.lineno}: {ast.unparse(node)} (libm: use swarmbt.kernels.pmath)")
        if isinstance(node, ast.Constant) and isinstance(node.value, str) and node.value == "float32":
            found.append(f"line {node.lineno}: 'float32'")
    return found


def _is_module(value: ast.expr) -> bool:
    return isinstance(value, ast.Name) and value.id in ("np", "numpy", "math")


def _makes_array(value: ast.expr | None) -> bool:
    return (isinstance(value, ast.Call) and isinstance(value.func, ast.Attribute) and _is_module(value.func.value)
            and value.func.attr in ARRAY_MAKERS)


MODULES = sorted(LIBRARY.glob("*.py"))


@pytest.mark.parametrize("path", MODULES, ids=[p.name for p in MODULES])
def test_node_module_is_fit(path: Path) -> None:
    assert problems(path.read_text(), path.name) == []


def test_the_library_has_its_nodes() -> None:
    """The check sees the node classes (a library moved elsewhere would pass vacuously)."""
    classes = [n for p in MODULES for n in ast.parse(p.read_text()).body if isinstance(n, ast.ClassDef)]
    assert len(MODULES) > 8 and len(classes) > 25


BAD = '''
import threading
import numpy as np
from swarmbt import pmath
from swarmbt.bt.context import all_rows
from swarmbt.world.geometry import segments
from swarmbt.nodes import Node

_SCRATCH = np.zeros(1000)
_LOCAL = threading.local()

class Long(Node):
    def update(self, ctx, idx):
        packed = ids.astype(np.float32).view(np.uint32)
        return np.arctan2(y, x) + np.sin(x) + "float32"
''' + "\n".join(f"    x{i} = {i}" for i in range(60)) + "\n"


def test_a_bad_module_is_caught() -> None:
    found = "\n".join(problems(BAD))
    for what in ("class Long is", "imports threading", "imports swarmbt.pmath", "imports swarmbt.bt.context",
                 "imports swarmbt.world.geometry", "an array made at import", "threading.local", "float32",
                 ".view(", "np.arctan2 (libm", "np.sin (libm", "'float32'"):
        assert what in found, what
    assert "swarmbt.nodes" not in found and "imports numpy" not in found


def test_the_node_library_contract_catches_an_executor_import() -> None:
    probe = (
        "import sys\n"
        f"sys.path.insert(0, {str(REPO / 'scripts')!r})\n"
        "import check_layers\n"
        "sys.exit(check_layers.main(['--no-logo', '--contract', 'node-library'],"
        " extra={'behaviors/_probe.py': 'from swarmbt.bt.context import all_rows\\n'}))\n"
    )
    done = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, cwd=REPO, timeout=120)
    assert done.returncode == 1, done.stdout + done.stderr
    assert "swarmbt.behaviors._probe -> swarmbt.bt.context" in done.stdout
