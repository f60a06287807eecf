"""The package installs as the ``swarmbt`` namespace only, an editable install serves the
repository's ``behaviors/`` and ``cli/`` folders (so edits there take effect at once), and a wheel
installed elsewhere runs the shipped scenarios by name from any folder, with no network."""

from __future__ import annotations

import json
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

import swarmbt.behaviors
import swarmbt.cli
from tests.shipped import ROOT


@pytest.fixture(scope="module")
def wheel(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The project's wheel, built from this checkout with the test environment's setuptools (no
    build isolation, so nothing is fetched)."""
    out_dir = tmp_path_factory.mktemp("dist")
    out = subprocess.run(
        [sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation", "--no-index", "-q",
         "-w", str(out_dir), str(ROOT)],
        capture_output=True, text=True, timeout=300,
    )
    assert out.returncode == 0, out.stderr[-2000:]
    (built,) = out_dir.glob("swarmbt-*.whl")
    return built


def test_every_package_folder_is_listed_for_the_wheel() -> None:
    """A package folder the setuptools list misses works in the checkout (an editable install finds
    it) and is missing from every wheel: each folder with an ``__init__.py`` must be listed."""
    import tomllib

    config = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]
    listed = set(config["packages"])
    folders = {"swarmbt." + ".".join(p.parent.relative_to(ROOT / "swarmbt").parts) if p.parent != ROOT / "swarmbt"
               else "swarmbt" for p in (ROOT / "swarmbt").rglob("__init__.py")}
    folders |= set(config["package-dir"]) - {"swarmbt"}
    assert folders <= listed, f"not in [tool.setuptools] packages: {sorted(folders - listed)}"


@pytest.mark.slow
def test_wheel_holds_only_the_swarmbt_namespace(wheel: Path) -> None:
    names = zipfile.ZipFile(wheel).namelist()
    tops = {n.split("/")[0] for n in names}
    assert tops == {"swarmbt", f"{wheel.name.split('-')[0]}-{wheel.name.split('-')[1]}.dist-info"}
    assert "swarmbt/behaviors/__init__.py" in names and "swarmbt/cli/app.py" in names
    assert "swarmbt/scenarios/adaptive.yaml" in names and "swarmbt/trees/gradient.yaml" in names
    assert not any(n.startswith(("behaviors/", "cli/", "scenarios/")) for n in names)
    shipped = {f"swarmbt/scenarios/{p.relative_to(ROOT / 'scenarios').as_posix()}"
               for p in (ROOT / "scenarios").rglob("*.yaml")}
    assert shipped <= set(names), f"scenario files missing from the wheel: {sorted(shipped - set(names))}"


def test_editable_install_serves_the_repository_folders() -> None:
    behaviors_dir = Path(swarmbt.behaviors.__file__).resolve().parent
    if not behaviors_dir.is_relative_to(ROOT):
        pytest.skip("swarmbt is not installed in editable mode from this checkout")
    assert behaviors_dir == ROOT / "behaviors"
    assert Path(swarmbt.cli.__file__).resolve().parent == ROOT / "cli"


def test_an_edit_in_behaviors_takes_effect_in_a_new_process(tmp_path: Path) -> None:
    behaviors_dir = Path(swarmbt.behaviors.__file__).resolve().parent
    if not behaviors_dir.is_relative_to(ROOT):
        pytest.skip("swarmbt is not installed in editable mode from this checkout")
    probe = ROOT / "behaviors" / "_editable_probe_test.py"
    probe.write_text("VALUE = 42\n")
    try:
        out = subprocess.run(
            [sys.executable, "-c", "import swarmbt.behaviors._editable_probe_test as m; print(m.VALUE)"],
            capture_output=True, text=True, timeout=60, cwd=tmp_path,
        )
        assert out.stdout.strip() == "42", out.stderr
    finally:
        probe.unlink()


def _installed_elsewhere(wheel: Path, where: Path) -> Path:
    """A fresh virtual environment with ``wheel`` installed in it (not editable) and the test
    environment's packages visible behind it; its Python."""
    import sysconfig
    import venv

    venv.EnvBuilder(with_pip=False).create(where)
    python = where / "bin" / "python"
    site = subprocess.run([str(python), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
                          capture_output=True, text=True, check=True).stdout.strip()
    # the dependencies come from the test environment: its site-packages, as a plain path (its own
    # .pth files, among them the editable install of this checkout, are not read from there)
    (Path(site) / "test_environment.pth").write_text(sysconfig.get_paths()["purelib"] + "\n", encoding="utf-8")
    out = subprocess.run(
        [sys.executable, "-m", "pip", "--python", str(python), "install", "--no-deps", "--no-index", "-q", str(wheel)],
        capture_output=True, text=True, timeout=300,
    )
    assert out.returncode == 0, out.stderr[-2000:]
    return python


@pytest.mark.slow
def test_an_installed_wheel_runs_shipped_scenarios_by_name_from_an_empty_folder(wheel: Path, tmp_path: Path) -> None:
    python = _installed_elsewhere(wheel, tmp_path / "venv")
    empty = tmp_path / "elsewhere"
    empty.mkdir()
    (empty / "mine.yaml").write_text(
        "name: mine\nextends: paper\nphases:\n  initial: gradient\n  gradient: {tree: gradient}\n", encoding="utf-8"
    )

    def swarmbt(*args: str) -> subprocess.CompletedProcess[str]:
        return subprocess.run([str(python), "-m", "swarmbt.cli.app", *args], cwd=empty, capture_output=True,
                              text=True, timeout=300)

    where = subprocess.run([str(python), "-c", "import swarmbt; print(swarmbt.__file__)"], cwd=empty,
                           capture_output=True, text=True, check=True).stdout.strip()
    assert Path(where).is_relative_to(tmp_path / "venv"), f"swarmbt imported from {where}, not the wheel"
    shipped = swarmbt("run", "adaptive", "--steps", "20", "--json")
    assert shipped.returncode == 0, shipped.stderr
    assert json.loads(shipped.stdout)["scenario"] == "adaptive"
    own = swarmbt("run", "mine.yaml", "--steps", "20", "--json")
    assert own.returncode == 0, own.stderr
    assert json.loads(own.stdout)["runs"][0]["steps_run"] == 20
    listed = swarmbt("scenarios", "--json")
    assert {"adaptive", "paper", "hoff2010-sweep"} <= {s["name"] for s in json.loads(listed.stdout)["scenarios"]}


def test_the_version_is_one_number_the_changelog_heads() -> None:
    import re
    from importlib.metadata import version

    from typer.testing import CliRunner

    import swarmbt
    from swarmbt.cli.app import app

    changelog = (ROOT / "CHANGELOG.md").read_text(encoding="utf-8")
    releases = re.findall(r"^## (\d+\.\d+\.\d+)\s*$", changelog, re.M)
    assert releases and releases[0] == swarmbt.__version__, "CHANGELOG.md's first release is the version"
    assert CliRunner().invoke(app, ["--version"]).output.strip() == f"swarmbt {swarmbt.__version__}"
    if Path(swarmbt.__file__).resolve().is_relative_to(ROOT):  # installed from this checkout
        assert version("swarmbt") == swarmbt.__version__, "reinstall: the installed metadata is stale"
