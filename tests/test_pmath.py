"""swarmbt.pmath: accurate, and the same bits on every machine.

Accuracy is checked against Python's ``math`` (the platform's libm, itself within about an ulp of
the truth). Machine independence is pinned by digests of the functions' outputs on inputs made by
the project's own integer hash: a machine whose NumPy or CPU made any of these functions differ
in a single bit fails here, before any trajectory does.
"""

from __future__ import annotations

import hashlib
import math

import numpy as np
import pytest

from swarmbt import pmath, rng


def _ulps(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return np.abs(np.asarray(a, dtype=np.float64).view(np.int64) - np.asarray(b, dtype=np.float64).view(np.int64))


def _inputs(count: int, draw: int) -> np.ndarray:
    """Uniform [0, 1) from the project's own counter-based hash: the same on every machine."""
    return rng.uniform(20261217, 0, rng.stream_id("test_pmath"), np.arange(count), draw)


ANGLES = np.concatenate(
    [
        (_inputs(20000, 0) - 0.5) * 14.0,  # headings and turns
        (_inputs(5000, 1) - 0.5) * 2000.0,  # clock angles and beyond
        (_inputs(2000, 2) - 0.5) * 2e-3,  # tiny
        np.arange(-40, 41) * (np.pi / 4),  # the octants themselves
        [0.0, -0.0, 1e-300, -1e-300, 5e-324],
    ]
)


def test_sin_and_cos_within_an_ulp_or_so_of_libm() -> None:
    s, c = pmath.sincos(ANGLES)
    want_s = np.array([math.sin(v) for v in ANGLES])
    want_c = np.array([math.cos(v) for v in ANGLES])
    assert _ulps(s, want_s).max() <= 2
    sizable = np.abs(want_c) > 1e-12  # near a zero of cos an ulp of the argument dominates
    assert _ulps(c[sizable], want_c[sizable]).max() <= 2
    assert np.abs(c - want_c).max() < 1e-15
    assert np.array_equal(pmath.sin(ANGLES), s) and np.array_equal(pmath.cos(ANGLES), c)


def test_atan2_within_an_ulp_or_so_of_libm_with_c_semantics() -> None:
    mag = np.exp((_inputs(20000, 3) - 0.5) * 60.0)
    y = (_inputs(20000, 4) - 0.5) * mag
    x = (_inputs(20000, 5) - 0.5) * np.exp((_inputs(20000, 6) - 0.5) * 60.0)
    got = pmath.atan2(y, x)
    want = np.array([math.atan2(a, b) for a, b in zip(y, x, strict=True)])
    assert _ulps(got, want).max() <= 2
    special_y = np.array([0.0, -0.0, 0.0, -0.0, 1.0, -1.0, np.inf, -np.inf, np.inf, 1.0, 0.0, 2.0])
    special_x = np.array([0.0, 0.0, -0.0, -0.0, 0.0, -0.0, 1.0, 1.0, -np.inf, np.inf, -1.0, -np.inf])
    want = np.array([math.atan2(a, b) for a, b in zip(special_y, special_x, strict=True)])
    got = pmath.atan2(special_y, special_x)
    assert np.array_equal(np.signbit(got), np.signbit(want))  # signed zeros and all
    assert _ulps(got, want).max() <= 1
    assert np.isnan(pmath.atan2(np.nan, 1.0)) and np.isnan(pmath.atan2(1.0, np.nan))


def test_log_within_an_ulp_or_so_of_libm() -> None:
    u = np.concatenate([_inputs(20000, 7), np.exp((_inputs(5000, 8) - 0.5) * 1400.0), [1.0, 2.0, 0.5, 5e-324]])
    u = u[u > 0]
    want = np.array([math.log(v) for v in u])
    assert _ulps(pmath.log(u), want).max() <= 2
    assert pmath.log(1.0) == 0.0
    special = pmath.log(np.array([0.0, -1.0, np.inf, np.nan]))
    assert special[0] == -np.inf and np.isnan(special[1]) and special[2] == np.inf and np.isnan(special[3])


def test_hypot_is_the_root_of_the_sum_of_squares_at_any_scale() -> None:
    x = (_inputs(5000, 9) - 0.5) * 4.0
    y = (_inputs(5000, 10) - 0.5) * 4.0
    assert np.array_equal(pmath.hypot(x, y), np.sqrt(x * x + y * y))
    for scale in (1e-200, 1e200):  # squares out of range: scaled by a power of two first
        got = pmath.hypot(x * scale, y * scale)
        assert np.allclose(got, np.sqrt(x * x + y * y) * scale, rtol=1e-15, atol=0)
    f32 = pmath.hypot(x.astype(np.float32), y.astype(np.float32))
    assert f32.dtype == np.float32


def test_wrap_angle_keeps_the_direction_and_lands_in_the_half_open_turn() -> None:
    a = (_inputs(20000, 11) - 0.5) * 200.0
    w = pmath.wrap_angle(a)
    assert (w > -np.pi).all() and (w <= np.pi).all()
    s0, c0 = pmath.sincos(a)
    s1, c1 = pmath.sincos(w)
    assert np.abs(s0 - s1).max() < 1e-13 and np.abs(c0 - c1).max() < 1e-13
    assert pmath.wrap_angle(np.pi) == np.pi and pmath.wrap_angle(-np.pi) == np.pi


def test_shapes_follow_the_inputs() -> None:
    assert np.shape(pmath.sin(0.5)) == () and float(pmath.sin(0.5)) == pytest.approx(math.sin(0.5), abs=1e-16)
    s, c = pmath.sincos(np.zeros((3, 4)))
    assert s.shape == c.shape == (3, 4)
    assert pmath.atan2(np.ones((2, 1)), np.ones(5)).shape == (2, 5)
    assert np.shape(pmath.log(2.0)) == () and np.shape(pmath.hypot(3.0, 4.0)) == ()
    assert pmath.row_sums(np.ones((4, 0))).tolist() == [0.0] * 4


def _digest(*arrays: np.ndarray) -> str:
    h = hashlib.sha256()
    for a in arrays:
        h.update(np.ascontiguousarray(a, dtype=np.float64).tobytes())
    return h.hexdigest()[:16]


# Recorded once; every supported machine must give these same bits.
GOLDEN = {
    "sincos": "10680cf2dffdf0de",
    "atan2": "2fb1c7bc03835a00",
    "log": "8e7023aa7a6a50d4",
    "row_sums": "dd718d0d240ab2b4",
}


def _golden_outputs() -> dict[str, tuple[np.ndarray, ...]]:
    y = (_inputs(4096, 12) - 0.5) * 3.0
    x = (_inputs(4096, 13) - 0.5) * 3.0
    scales = np.ldexp(1.0, (_inputs(4096, 15) * 80.0).astype(np.int64) - 40)  # exact powers of two
    rows = ((_inputs(4096, 14) - 0.5) * scales).reshape(128, 32)
    return {
        "sincos": pmath.sincos(ANGLES),
        "atan2": (pmath.atan2(y, x),),
        "log": (pmath.log(_inputs(4096, 16) + 2.0**-60),),
        "row_sums": (pmath.row_sums(rows), pmath.row_sums(rows[:, :5]), pmath.row_sums(np.tile(rows, (1, 10)))),
    }


@pytest.mark.parametrize("name", sorted(GOLDEN))
def test_outputs_are_the_recorded_bits(name: str) -> None:
    assert _digest(*_golden_outputs()[name]) == GOLDEN[name]
