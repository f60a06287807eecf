"""Pool and Dask workers set the allocator for large worlds themselves (the command line sets it
for its own process only): a worker whose unit holds a world of more than ``LARGE_WORLD`` robots
keeps freed memory, one of small worlds leaves its allocator alone, and the switch turns it off."""

from __future__ import annotations

import os
import platform
import sys

import pytest

from swarmbt import allocator
from swarmbt.experiments import executors
from swarmbt.experiments.executors import PoolExecutor, largest_world, prepare_worker
from swarmbt.experiments.work import TaskPart, UnitTask
from swarmbt.scenario.loader import load_scenario
from tests.shipped import ROOT


def _task(*robots: int, steps: int = 1) -> UnitTask:
    """A unit whose cells are the gradient scenario at these swarm sizes, one seed each."""
    parts = []
    for n in robots:
        loaded = load_scenario(ROOT / "scenarios" / "gradient.yaml", [f"swarm.robots={n}", f"steps={steps}"])
        parts.append(TaskPart(loaded.data, loaded.content_hash, (0,)))
    first = parts[0]
    return UnitTask(key=f"unit-{'-'.join(map(str, robots))}", document=first.document,
                    content_hash=first.content_hash, seeds=first.seeds, more=tuple(parts[1:]))


class _Recorder:
    def __init__(self) -> None:
        self.asked: list[int] = []

    def __call__(self, robots: int) -> bool:
        self.asked.append(robots)
        return robots > allocator.LARGE_WORLD


def test_the_largest_world_of_a_unit_decides(monkeypatch: pytest.MonkeyPatch) -> None:
    record = _Recorder()
    monkeypatch.setattr(allocator, "for_large_worlds", record)
    assert largest_world(_task(20, 400)) == 400
    assert prepare_worker(_task(20, 400)) is True
    assert prepare_worker(_task(20)) is False
    assert record.asked == [400, 20]
    no_swarm = UnitTask(key="bare", document={"name": "bare"}, content_hash="", seeds=(0,))
    assert largest_world(no_swarm) == 0  # the default swarm: small


def _applied_here() -> bool | None:
    """In a pool worker: whether this process's allocator setting is in force (``None``: never tried)."""
    return allocator._applied


@pytest.mark.skipif(not sys.platform.startswith("linux") or platform.libc_ver()[0] != "glibc", reason="glibc's")
def test_a_pool_worker_applies_the_setting_before_a_large_unit(monkeypatch: pytest.MonkeyPatch) -> None:
    for name in [k for k in os.environ if k.startswith("MALLOC_")]:
        monkeypatch.delenv(name)
    monkeypatch.delenv(allocator.SWITCH, raising=False)
    with PoolExecutor(1) as pool:
        assert pool._pool is not None
        assert pool._pool.submit(_applied_here).result() is None  # a fresh worker: left alone
        [result] = [r for r in pool.results([_task(allocator.LARGE_WORLD + 1)]) if r.final]
        assert len(result.results) == 1
        assert pool._pool.submit(_applied_here).result() is True
    assert executors.run_pool_unit.__module__ == "swarmbt.experiments.executors"


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="the settings are tried on Linux only")
def test_the_switch_keeps_a_worker_from_applying_it(monkeypatch: pytest.MonkeyPatch) -> None:
    calls: list[tuple[int, int]] = []

    class _Libc:
        def __init__(self, _name: object) -> None:
            self.mallopt = lambda param, value: calls.append((param, value)) or 1

    monkeypatch.setattr(allocator.ctypes, "CDLL", _Libc)
    monkeypatch.setattr(allocator, "_applied", None)
    for name in [k for k in os.environ if k.startswith("MALLOC_")]:
        monkeypatch.delenv(name)
    monkeypatch.setenv(allocator.SWITCH, "0")
    assert prepare_worker(_task(allocator.LARGE_WORLD + 1)) is False
    assert calls == []
    monkeypatch.delenv(allocator.SWITCH)
    assert prepare_worker(_task(allocator.LARGE_WORLD + 1)) is True
    assert calls == list(allocator.SETTINGS)
