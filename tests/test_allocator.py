"""The allocator settings for large worlds: applied once where glibc has them, left alone where the
environment chose its own, never by a library call (only the command line opts in, for large
worlds), and never a change to a result."""

from __future__ import annotations

import os
import platform
import subprocess
import sys

import pytest

from swarmbt import allocator

_CHILD = "from swarmbt import allocator; print(allocator.keep_freed_memory(), allocator.keep_freed_memory())"


def _child(env: dict[str, str]) -> str:
    return subprocess.run([sys.executable, "-c", _CHILD], env=env, capture_output=True, text=True,
                          check=True).stdout.split()


@pytest.mark.skipif(not sys.platform.startswith("linux") or platform.libc_ver()[0] != "glibc", reason="glibc's")
def test_applied_once_with_glibc_unless_the_environment_sets_a_tunable() -> None:
    env = {k: v for k, v in os.environ.items() if not k.startswith("MALLOC_")}
    assert _child(env) == ["True", "True"]
    assert _child({**env, "MALLOC_ARENA_MAX": "2"}) == ["False", "False"]


class _Mallopt:
    """A ``mallopt`` that records its calls and accepts or refuses every setting (and, as a ctypes
    function does, takes ``argtypes`` and ``restype``)."""

    def __init__(self, accepts: bool) -> None:
        self.calls: list[tuple[int, int]] = []
        self.accepts = accepts
        self.argtypes: object = None
        self.restype: object = None

    def __call__(self, param: int, value: int) -> int:
        self.calls.append((param, value))
        return 1 if self.accepts else 0


class _FakeLibc:
    """Stands in for ``ctypes.CDLL``: the C library it opens has only :class:`_Mallopt`."""

    def __init__(self, accepts: bool) -> None:
        self.mallopt = _Mallopt(accepts)

    @property
    def calls(self) -> list[tuple[int, int]]:
        return self.mallopt.calls

    def __call__(self, _name: object) -> _FakeLibc:
        return self


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="the settings are tried on Linux only")
@pytest.mark.parametrize("accepts", [True, False])
def test_the_settings_are_asked_for_once_and_the_answer_kept(monkeypatch: pytest.MonkeyPatch, accepts: bool) -> None:
    libc = _FakeLibc(accepts)
    monkeypatch.setattr(allocator.ctypes, "CDLL", libc)
    monkeypatch.setattr(allocator, "_applied", None)
    for name in [k for k in os.environ if k.startswith("MALLOC_")]:
        monkeypatch.delenv(name)
    assert allocator.keep_freed_memory() is accepts
    first = list(libc.calls)
    assert allocator.keep_freed_memory() is accepts
    assert libc.calls == first, "asked again"
    assert first == (list(allocator.SETTINGS) if accepts else [allocator.SETTINGS[0]])


def test_a_tunable_in_the_environment_leaves_the_allocator_alone(monkeypatch: pytest.MonkeyPatch) -> None:
    libc = _FakeLibc(True)
    monkeypatch.setattr(allocator.ctypes, "CDLL", libc)
    monkeypatch.setattr(allocator, "_applied", None)
    monkeypatch.setenv("MALLOC_ARENA_MAX", "2")
    assert allocator.keep_freed_memory() is False
    assert libc.calls == []


def _fresh_allocator(monkeypatch: pytest.MonkeyPatch) -> _FakeLibc:
    libc = _FakeLibc(True)
    monkeypatch.setattr(allocator.ctypes, "CDLL", libc)
    monkeypatch.setattr(allocator, "_applied", None)
    for name in [k for k in os.environ if k.startswith("MALLOC_")]:
        monkeypatch.delenv(name)
    monkeypatch.delenv(allocator.SWITCH, raising=False)
    return libc


@pytest.mark.slow  # builds a world of 251 robots
@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="the settings are tried on Linux only")
def test_a_simulation_of_a_large_world_leaves_the_allocator_alone(monkeypatch: pytest.MonkeyPatch) -> None:
    from swarmbt.scenario.loader import load_scenario
    from swarmbt.sim import Simulation

    libc = _fresh_allocator(monkeypatch)
    robots = allocator.LARGE_WORLD + 1
    loaded = load_scenario("scenarios/gradient.yaml", [f"swarm.robots={robots}"])
    sim = Simulation(loaded.model, loaded.trees, [0], steps=1)  # where the settings used to be applied
    assert sim.n == robots
    assert libc.calls == [] and allocator._applied is None


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="the settings are tried on Linux only")
def test_the_command_line_opts_in_for_large_worlds_unless_switched_off(monkeypatch: pytest.MonkeyPatch) -> None:
    libc = _fresh_allocator(monkeypatch)
    assert allocator.for_large_worlds(allocator.LARGE_WORLD) is False
    assert libc.calls == [], "a world of LARGE_WORLD robots is not large"
    monkeypatch.setenv(allocator.SWITCH, "0")
    assert allocator.for_large_worlds(10_000) is False
    assert libc.calls == []
    monkeypatch.delenv(allocator.SWITCH)
    assert allocator.for_large_worlds(allocator.LARGE_WORLD + 1) is True
    assert libc.calls == list(allocator.SETTINGS)
