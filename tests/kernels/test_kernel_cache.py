"""The compiled kernels outside the test process: the same bits for a generic CPU as for the host's,
and a cache that works from a read-only install.

Both start fresh interpreters that compile cold (no cache shared with this process), so both are
slow-marked; the two CPU runs go in parallel.
"""

from __future__ import annotations

import os
import shutil
import stat
import subprocess
import sys
from pathlib import Path

import pytest

import swarmbt

pytestmark = pytest.mark.slow

ROOT = Path(swarmbt.__file__).resolve().parent.parent

ALL_KERNELS = """
import hashlib, sys
import numpy as np
import numba
from swarmbt.kernels import clock, pmath, reductions, search, springs, steering

rng = np.random.default_rng(424242)
x = np.concatenate([rng.integers(0, 2**64, 4096, dtype=np.uint64).view(np.float64), rng.uniform(-30, 30, 4096)])
y = np.roll(x, 77)
pos = rng.uniform(0.0, 3.0, (2, 120, 2))
counts = rng.integers(0, 4, 300)
indptr = np.concatenate([[0], np.cumsum(counts)])
p = int(indptr[-1])
rel_x, rel_y = rng.normal(size=p), rng.normal(size=p)
dist = np.hypot(rel_x, rel_y)
links = rng.random(p) < 0.8
bearing = rng.uniform(-np.pi, np.pi, p)
want = rng.uniform(-np.pi, np.pi, 300)
side = rng.choice([-1.0, 1.0], 300)
spun = rng.choice([-1, 0, 1], 300).astype(np.int8)
blocked = rng.random(300) < 0.3
with np.errstate(all="ignore"):
    out = [
        *pmath.sincos(x), pmath.atan2(y, x), pmath.wrap_angle(x), pmath.hypot(y, x), pmath.log(x),
        *search.neighbour_pairs(pos, 0.4),
        *reductions.segment_sums(np.stack([rel_x, rel_y]), indptr),
        *springs.spring_sums(indptr, rel_x, rel_y, dist, links, 1.0, 0.5, 1.0),
        *clock.clock_force(want * 30, want, counts, 0.3, 600.0, 200.0),
        *steering.steer(indptr, bearing, blocked, want, side, spun, 0.4),
    ]
digest = hashlib.sha256(b"".join(np.ascontiguousarray(a).tobytes() for a in out)).hexdigest()
print(numba.config.CPU_NAME or "host", digest)
"""


def _env(**changes: str | None) -> dict[str, str]:
    env = dict(os.environ)
    for key in ("NUMBA_CACHE_DIR", "NUMBA_CPU_NAME", "NUMBA_CPU_FEATURES", "SWARMBT_KERNELS"):
        env.pop(key, None)
    for key, value in changes.items():
        if value is None:
            env.pop(key, None)
        else:
            env[key] = value
    return env


def test_a_generic_cpu_gives_the_hosts_bits(tmp_path: Path) -> None:
    runs = {
        "generic": _env(NUMBA_CACHE_DIR=str(tmp_path / "generic"), NUMBA_CPU_NAME="generic", NUMBA_CPU_FEATURES=""),
        "host": _env(NUMBA_CACHE_DIR=str(tmp_path / "host")),
    }
    procs = {
        name: subprocess.Popen([sys.executable, "-c", ALL_KERNELS], env=env, cwd=ROOT, text=True,
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE)
        for name, env in runs.items()
    }
    lines = {}
    for name, proc in procs.items():
        out, err = proc.communicate(timeout=600)
        assert proc.returncode == 0, err
        lines[name] = out.split()
    assert lines["generic"][0] == "generic" and lines["host"][0] == "host"
    assert lines["generic"][1] == lines["host"][1]
    assert list((tmp_path / "generic").rglob("*.nbi")) and list((tmp_path / "host").rglob("*.nbi"))


CLOCK_ONCE = """
import numpy as np
from swarmbt.kernels import clock
import swarmbt
fx, fy, th = clock.clock_force(np.array([0.0, 1.0]), np.array([0.5, -0.5]), np.array([1, 0]), 0.3, 600.0, 200.0)
hits = sum(clock._clock_force_loop.stats.cache_hits.values())
print(swarmbt.__file__, hits, fx.tobytes().hex(), th.tobytes().hex())
"""


def _read_only_copy(dest: Path) -> Path:
    """The package copied to ``dest`` with no way to write beside its sources."""
    shutil.copytree(ROOT / "swarmbt", dest / "swarmbt", ignore=shutil.ignore_patterns("__pycache__", "*.pyc"))
    shutil.copytree(ROOT / "behaviors", dest / "behaviors", ignore=shutil.ignore_patterns("__pycache__", "*.pyc"))
    if os.geteuid() == 0:
        # root writes through permission bits: a file where numba would make __pycache__ refuses it
        (dest / "swarmbt" / "kernels" / "__pycache__").write_text("")
    for path in [dest, *dest.rglob("*")]:
        mode = path.stat().st_mode
        path.chmod(mode & ~(stat.S_IWUSR | stat.S_IWGRP | stat.S_IWOTH))
    return dest


def test_a_read_only_install_caches_in_the_users_cache_directory(tmp_path: Path) -> None:
    install = _read_only_copy(tmp_path / "install")
    home, cache = tmp_path / "home", tmp_path / "xdg"
    home.mkdir()
    env = _env(HOME=str(home), XDG_CACHE_HOME=str(cache), PYTHONPATH=str(install), PYTHONDONTWRITEBYTECODE="1")
    try:
        first, second = (
            subprocess.run([sys.executable, "-c", CLOCK_ONCE], env=env, cwd=tmp_path, text=True,
                           capture_output=True, timeout=600, check=True).stdout.split()
            for _ in range(2)
        )
        assert first[0].startswith(str(install))  # the copy was imported, not the working tree
        assert first[1] == "0" and int(second[1]) > 0  # compiled once, then loaded from the cache
        assert first[2:] == second[2:]
        assert list((cache / "numba").rglob("*clock*.nbi")), "no cache in $XDG_CACHE_HOME/numba"
        assert not list(install.rglob("*.nbi"))
    finally:
        for path in [install, *install.rglob("*")]:
            path.chmod(path.stat().st_mode | stat.S_IWUSR)
