"""swarmbt.kernels.pmath: the compiled portable math gives swarmbt.pmath's bits, for every input.

The NumPy module is the reference. Equality is on the bit patterns (``.view(np.uint64)``), so NaN
payloads, signed zeros and subnormals count too.
"""

from __future__ import annotations

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from swarmbt import pmath
from swarmbt.kernels import pmath as kp

ANY_FLOAT = st.floats(allow_nan=True, allow_infinity=True, allow_subnormal=True)
SPECIAL = np.array(
    [0.0, -0.0, np.inf, -np.inf, np.nan, -np.nan, 5e-324, -5e-324, 2.2250738585072014e-308, 1e-300,
     1.7976931348623157e308, -1.7976931348623157e308, 2.0**52, 2.0**52 + 1.0, 2.0**63 * 1.6, 0.5, -0.5,
     np.pi, -np.pi, np.pi / 2, np.pi / 4, 1e22, -1e22, 7 / 16, 11 / 16, 19 / 16, 39 / 16]
)

UNARY = ("sin", "cos", "wrap_angle", "log")
BINARY = ("atan2", "hypot")


def _bits(x: np.ndarray) -> np.ndarray:
    return np.asarray(x, dtype=np.float64).view(np.uint64)


def _same(a: np.ndarray, b: np.ndarray) -> bool:
    return np.shape(a) == np.shape(b) and np.array_equal(_bits(a), _bits(b))


def _inputs(count: int) -> np.ndarray:
    """Random bit patterns (every exponent, NaN payloads, subnormals) and ordinary angles."""
    rng = np.random.default_rng(20260128)
    bits = rng.integers(0, 2**64, count, dtype=np.uint64, endpoint=False).view(np.float64)
    return np.concatenate([bits, rng.uniform(-40.0, 40.0, count), SPECIAL])


def test_a_million_inputs_and_the_special_values_give_the_same_bits() -> None:
    x = _inputs(1 << 19)
    y = np.roll(x, 12345)
    with np.errstate(all="ignore"):
        for name in UNARY:
            assert _same(getattr(kp, name)(x), getattr(pmath, name)(x)), name
        for name in BINARY:
            assert _same(getattr(kp, name)(y, x), getattr(pmath, name)(y, x)), name
            # every special value against every other
            a, b = np.meshgrid(SPECIAL, SPECIAL)
            assert _same(getattr(kp, name)(a, b), getattr(pmath, name)(a, b)), name
        s, c = kp.sincos(x)
        ps, pc = pmath.sincos(x)
        assert _same(s, ps) and _same(c, pc)


@given(ANY_FLOAT)
def test_unary_functions_are_the_numpy_modules_bit_for_bit(x: float) -> None:
    with np.errstate(all="ignore"):
        for name in UNARY:
            assert _same(getattr(kp, name)(x), getattr(pmath, name)(x)), name
        assert _same(np.array(kp.sincos(x)), np.array(pmath.sincos(x)))
        assert _same(np.float64(kp.sin_scalar(x)), pmath.sin(x))
        assert _same(np.float64(kp.rint_scalar(x)), np.rint(np.float64(x)))


@given(ANY_FLOAT, ANY_FLOAT)
def test_binary_functions_are_the_numpy_modules_bit_for_bit(y: float, x: float) -> None:
    with np.errstate(all="ignore"):
        for name in BINARY:
            assert _same(getattr(kp, name)(y, x), getattr(pmath, name)(y, x)), name
        assert _same(np.float64(kp.atan2_scalar(y, x)), pmath.atan2(y, x))


def test_shapes_follow_the_numpy_module_empty_and_zero_dimensional_included() -> None:
    for x in (np.zeros(0), np.float64(0.3), np.arange(6.0).reshape(2, 3)):
        assert np.shape(kp.sin(x)) == np.shape(pmath.sin(x))
        assert np.shape(kp.sincos(x)[1]) == np.shape(pmath.sincos(x)[1])
    assert np.shape(kp.atan2(np.ones((2, 1)), np.ones(3))) == (2, 3)
    assert kp.hypot(np.float32(3.0), np.float32(4.0)).dtype == np.float32  # the inputs' precision
