"""The golden digests (tests/golden/digests.json) reproduce: on this machine's own CPU dispatch, and
with every optional CPU feature it has switched off.

The second run is the cross-machine check made on one machine: NumPy's dispatch is narrowed to its
baseline with ``NPY_DISABLE_CPU_FEATURES``, glibc's libm is told not to pick its FMA and AVX
variants (``GLIBC_TUNABLES``), BLAS runs one thread of its plainest kernel, and the compiled kernels
are built afresh for a generic x86-64 (``NUMBA_CPU_NAME=generic``: no AVX, no FMA). Before
:mod:`swarmbt.pmath`, the sweeper's and adaptive's digests changed under exactly these settings.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
from typer.testing import CliRunner

from swarmbt.cli.app import app
from swarmbt.golden import compute, read_entries
from tests.shipped import scenario_files

ROOT = Path(__file__).resolve().parents[1]
FILE = ROOT / "tests" / "golden" / "digests.json"
ENTRIES = read_entries(FILE)


def optional_cpu_features() -> list[str]:
    """The CPU features NumPy may dispatch to beyond its baseline and found on this machine."""
    try:
        from numpy._core import _multiarray_umath as umath
    except ImportError:  # NumPy 1.x
        from numpy.core import _multiarray_umath as umath  # type: ignore[no-redef]
    found = getattr(umath, "__cpu_features__", {})
    return [f for f in getattr(umath, "__cpu_dispatch__", []) if found.get(f)]


def features_off_env(cache_dir: Path) -> dict[str, str]:
    """NumPy, glibc's libm, OpenBLAS and the kernels' compiler all held to a CPU's baseline.

    ``NUMBA_CPU_NAME=generic`` with no extra features compiles the kernels for a generic x86-64 (no
    AVX, no FMA); they are compiled afresh into ``cache_dir``, so the host's cached code is not used.
    """
    env = dict(os.environ)
    env["NUMBA_CPU_NAME"] = "generic"
    env["NUMBA_CPU_FEATURES"] = ""
    env["NUMBA_CACHE_DIR"] = str(cache_dir)
    env.pop("SWARMBT_KERNELS", None)
    env["NPY_DISABLE_CPU_FEATURES"] = " ".join(optional_cpu_features())
    env["GLIBC_TUNABLES"] = "glibc.cpu.hwcaps=-AVX2,-FMA,-FMA4,-AVX,-AVX512F,-AVX512DQ"
    env["OPENBLAS_NUM_THREADS"] = env["OMP_NUM_THREADS"] = env["MKL_NUM_THREADS"] = "1"
    env["OPENBLAS_CORETYPE"] = "Prescott"
    env["MKL_CBWR"] = "COMPATIBLE"
    return env


def test_every_shipped_scenario_has_golden_digests() -> None:
    covered = {e.scenario for e in ENTRIES}
    shipped = {p.relative_to(ROOT).as_posix() for p in scenario_files()}
    assert shipped <= covered, f"no golden digests for {sorted(shipped - covered)}"
    assert all(len(e.state_digest) == 64 for e in ENTRIES)


@pytest.mark.slow
def test_golden_digests_reproduce() -> None:
    got = compute(ENTRIES, ROOT)
    bad = [f"{e.scenario} seed {e.seed}" for e, g in zip(ENTRIES, got, strict=True) if g != e.state_digest]
    assert bad == []


@pytest.mark.slow
def test_golden_digests_reproduce_with_optional_cpu_features_off(tmp_path: Path) -> None:
    env = features_off_env(tmp_path / "numba-cache")
    probe = subprocess.run(  # the settings really took: NumPy reports the features off
        [sys.executable, "-c", "from numpy._core import _multiarray_umath as u; "
         "print(sorted(f for f in u.__cpu_dispatch__ if u.__cpu_features__.get(f)))"],
        env=env, capture_output=True, text=True, check=True,
    )
    assert probe.stdout.strip() == "[]"
    probe = subprocess.run(  # and the kernels' compiler targets the generic CPU, compiled (not references)
        [sys.executable, "-c", "import numba, swarmbt.kernels as k; print(numba.config.CPU_NAME, k.MODE)"],
        env=env, capture_output=True, text=True, check=True,
    )
    assert probe.stdout.split() == ["generic", "compiled"]
    done = subprocess.run([sys.executable, str(ROOT / "scripts" / "make_golden.py"), "--check"], env=env,
                          capture_output=True, text=True, cwd=ROOT)
    assert done.returncode == 0, done.stdout + done.stderr
    assert f"{len(ENTRIES)} of {len(ENTRIES)} golden digests reproduced" in done.stdout


@pytest.mark.slow
def test_the_cli_reproduces_a_golden_digest_as_the_contract_says() -> None:
    entry = next(e for e in ENTRIES if e.scenario == "scenarios/random_walk.yaml")
    args = ["run", str(ROOT / entry.scenario), "--seed", str(entry.seed), "--steps", str(entry.steps), "--json"]
    for item in entry.overrides():
        args += ["--set", item]
    result = CliRunner().invoke(app, args)
    assert result.exit_code == 0, result.output
    assert json.loads(result.stdout)["runs"][0]["state_digest"] == entry.state_digest
