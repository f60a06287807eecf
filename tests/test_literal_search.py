"""The literal-constants search (scripts/literal_search.py) judges shapes by the rules it states:
on hand-built position series, a line that forms, stays connected and turns passes; a clump round
the nest, a 2-D disc, a line torn in two and a line that stands still each fail, for their own
reason."""

from __future__ import annotations

import importlib.util
import math
import sys
from pathlib import Path
from types import ModuleType

import numpy as np
import pytest


def _script() -> ModuleType:
    path = Path(__file__).resolve().parents[1] / "scripts" / "literal_search.py"
    spec = importlib.util.spec_from_file_location("literal_search", path)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # dataclasses look their module up by name
    spec.loader.exec_module(module)
    return module


LS = _script()
RANGE = 1.5
ANCHOR = 0.2
N = 10
PULLERS = [N - 2, N - 1]
RULES = LS.Rules(steps=400, every=20, settle=40)


def _line(angle: float, spacing: float = 0.5, gap_after: int | None = None, gap: float = 0.0) -> np.ndarray:
    """N robots on a ray from the nest at ``angle``; the two pullers the outermost; optionally a
    gap of ``gap`` metres after robot ``gap_after``."""
    r = 0.1 + spacing * np.arange(N)
    if gap_after is not None:
        r[gap_after + 1:] += gap
    return np.stack([r * math.cos(angle), r * math.sin(angle)], axis=-1)


def _series(shape, steps: int = RULES.steps) -> list[np.ndarray]:
    """One world's positions at steps 0..steps, as (1, N, 2) arrays."""
    return [shape(t)[None] for t in range(steps + 1)]


def _turning(turns: float):
    return lambda t: _line(2 * math.pi * turns * t / RULES.steps)


def test_a_line_that_turns_passes() -> None:
    verdict = LS.judge_series(_series(_turning(1.2)), RANGE, ANCHOR, PULLERS, RULES)
    assert {k: bool(v[0]) for k, v in verdict.items()} == {
        "forms": True, "connected": True, "turns": True, "works": True}


def test_a_line_turning_clockwise_or_too_little_does_not_turn() -> None:
    for turns in (-1.2, 0.8):
        verdict = LS.judge_series(_series(_turning(turns)), RANGE, ANCHOR, PULLERS, RULES)
        assert verdict["forms"][0] and verdict["connected"][0]
        assert not verdict["turns"][0] and not verdict["works"][0]


def test_a_clump_at_the_nest_fails_to_form_even_if_its_pullers_circle() -> None:
    rng = np.random.default_rng(1)
    clump = rng.uniform(-0.15, 0.15, size=(N, 2))

    def shape(t: int) -> np.ndarray:
        pos = clump.copy()
        a = 2 * math.pi * 1.5 * t / RULES.steps
        pos[PULLERS] = [[0.2 * math.cos(a), 0.2 * math.sin(a)], [0.2 * math.cos(a + 0.3), 0.2 * math.sin(a + 0.3)]]
        return pos

    verdict = LS.judge_series(_series(shape), RANGE, ANCHOR, PULLERS, RULES)
    assert verdict["connected"][0] and verdict["turns"][0]
    assert not verdict["forms"][0] and not verdict["works"][0]


def test_a_line_dragged_off_the_nest_is_not_a_line() -> None:
    adrift = _series(lambda t: _line(2 * math.pi * 1.2 * t / RULES.steps, spacing=0.2) + 1.0)
    verdict = LS.judge_series(adrift, RANGE, ANCHOR, PULLERS, RULES)
    assert verdict["connected"][0] and not verdict["forms"][0]


def test_a_disc_round_the_nest_is_not_a_line() -> None:
    ring = np.linspace(0, 2 * math.pi, N, endpoint=False)
    disc = np.stack([2.0 * np.cos(ring), 2.0 * np.sin(ring)], axis=-1)  # neighbours 1.24 m apart
    verdict = LS.judge_series(_series(lambda t: disc), RANGE, ANCHOR, PULLERS, RULES)
    assert verdict["connected"][0]
    assert not verdict["forms"][0]


def test_a_line_torn_in_two_is_not_connected() -> None:
    torn = _series(lambda t: _line(2 * math.pi * 1.2 * t / RULES.steps, gap_after=4, gap=1.2))
    verdict = LS.judge_series(torn, RANGE, ANCHOR, PULLERS, RULES)
    assert verdict["forms"][0] and verdict["turns"][0]
    assert not verdict["connected"][0] and not verdict["works"][0]


def test_worlds_of_a_batch_are_judged_apart_and_a_failed_one_is_known_early() -> None:
    steps = RULES.steps
    good = [_turning(1.2)(t) for t in range(steps + 1)]
    torn = [_line(0.0, gap_after=4, gap=1.2) for _ in range(steps + 1)]
    judge = LS.Judge(RULES, RANGE, ANCHOR, np.stack([good[0], torn[0]]), np.asarray(PULLERS))
    for t in range(1, 5 * RULES.every + 1):
        judge.observe(t, np.stack([good[t], torn[t]]))
    assert judge.hopeless().tolist() == [False, True]


@pytest.mark.parametrize("comm_range, connected", [(0.6, True), (0.4, False)])
def test_one_component_follows_the_radio_range(comm_range: float, connected: bool) -> None:
    assert LS.one_component(_line(0.3)[None], comm_range).tolist() == [connected]
