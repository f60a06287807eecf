"""The allocator settings for large worlds: applied once where glibc has them, left alone where the
environment chose its own, and never a change to a result."""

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


def test_the_answer_is_kept() -> None:
    assert allocator.keep_freed_memory() is allocator.keep_freed_memory()
