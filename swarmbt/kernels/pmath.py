"""The portable math compiled: :mod:`swarmbt.pmath`'s functions one number at a time, same bits.

Compiled kernels cannot call NumPy's ufunc-at-a-time portable math, and must not call the
compiler's own ``sin``/``atan2`` (libm's or SVML's, which differ between CPUs in the last bit). The
scalar functions here (``sin_scalar``, ``sincos_scalar``, ``atan2_scalar``, ...) are the same fdlibm
operations as :mod:`swarmbt.pmath` in the same order -- IEEE basic operations only -- so a kernel
that calls them computes exactly what the NumPy module computes, for every input, special values
included. Call them from a function decorated with :func:`swarmbt.kernels._compile.compiled`.

The array functions (``sin``, ``cos``, ``sincos``, ``atan2``, ``wrap_angle``, ``hypot``, ``log``) take
array-likes as :mod:`swarmbt.pmath` does and are bound by :func:`~swarmbt.kernels._compile.choose`:
the compiled loop over the scalar function, or ``<name>_reference``, which *is* the NumPy module's
function (the version a reader checks). Property tests hold the two equal bit for bit.

Two details the NumPy module leaves to NumPy and this module spells out:

* ``rint`` is the round-half-even of the default rounding mode, by adding and subtracting 2**52
  (exact below 2**52, where a float can hold a fraction; above it every float is an integer);
* a quadrant count beyond ``int64`` (|x| >= 2**63 · π/2, inf, NaN) is ``INT64_MIN``, which is what
  NumPy's ``astype(np.int64)`` gives on x86-64; its low two bits are 0 (quadrant 0).
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
from numpy.typing import ArrayLike, NDArray

from swarmbt import pmath as _np_pmath
from swarmbt.kernels._compile import choose, compiled, flat_f64

F64 = NDArray[np.float64]

# -- the constants, the NumPy module's own ---------------------------------------------------------

_INV_PIO2 = _np_pmath._INV_PIO2
_PIO2_1 = _np_pmath._PIO2_1
_PIO2_2 = _np_pmath._PIO2_2
_PIO2_3 = _np_pmath._PIO2_3
S1, S2, S3, S4, S5, S6 = _np_pmath._S
C1, C2, C3, C4, C5, C6 = _np_pmath._C
AT0, AT1, AT2, AT3, AT4, AT5, AT6, AT7, AT8, AT9, AT10 = _np_pmath._AT
_B0, _B1, _B2, _B3 = _np_pmath._BREAKS
_RED_A = _np_pmath._RED_A.copy()
_RED_B = _np_pmath._RED_B.copy()
_RED_C = _np_pmath._RED_C.copy()
_RED_D = _np_pmath._RED_D.copy()
_ATAN_HI = _np_pmath._ATAN_HI.copy()
_ATAN_LO = _np_pmath._ATAN_LO.copy()
_PI = _np_pmath._PI
_PI_LO = _np_pmath._PI_LO
_LN2_HI = _np_pmath._LN2_HI
_LN2_LO = _np_pmath._LN2_LO
LG1, LG3, LG5, LG7 = _np_pmath._LG_ODD
LG2, LG4, LG6 = _np_pmath._LG_EVEN
_SQRT_HALF = _np_pmath._SQRT_HALF
_HYPOT_LO, _HYPOT_HI = _np_pmath._HYPOT_SAFE
_HYPOT_SCALE = _np_pmath._HYPOT_SCALE
_HYPOT_UNSCALE = 1.0 / _np_pmath._HYPOT_SCALE
# wrap_angle's constants, written as the NumPy module writes them (the same Python float arithmetic)
_INV_TWO_PI = 1.0 / (2.0 * _PI)
_TURN_1 = 2.0 * _PIO2_1 * 2.0
_TURN_2 = 4.0 * _PIO2_2
_TURN_3 = 4.0 * _PIO2_3
_TWO_PI = 2.0 * _PI

_TWO_52 = 4503599627370496.0
_TWO_63 = 9223372036854775808.0
_INT64_MIN = -(2**63)


# -- scalar functions, for compiled kernels ------------------------------------------------------------


@compiled
def rint_scalar(x: float) -> float:
    """``np.rint``: round half to even, the sign kept (``-0.3`` gives ``-0.0``); inf and NaN pass."""
    a = abs(x)
    if a < _TWO_52:
        return math.copysign((a + _TWO_52) - _TWO_52, x)
    return x


@compiled
def _quadrant(n: float) -> int:
    """``n`` (an integral float) as an int64, as NumPy's ``astype`` gives it on x86-64."""
    if abs(n) < _TWO_63:
        return int(n)
    return _INT64_MIN


@compiled
def sincos_scalar(x: float) -> tuple[float, float]:
    """``(sin(x), cos(x))``: :func:`swarmbt.pmath.sincos` of one number."""
    n = rint_scalar(x * _INV_PIO2)
    r = x - n * _PIO2_1
    r -= n * _PIO2_2
    r -= n * _PIO2_3
    q = _quadrant(n)
    z = r * r
    s = z * S6
    s += S5
    s *= z
    s += S4
    s *= z
    s += S3
    s *= z
    s += S2
    s *= z
    s += S1
    s *= z * r
    s += r
    c = z * C6
    c += C5
    c *= z
    c += C4
    c *= z
    c += C3
    c *= z
    c += C2
    c *= z
    c += C1
    c *= z
    c *= z
    hz = z * 0.5
    w = 1.0 - hz
    tail = 1.0 - w
    tail -= hz
    tail += c
    w += tail
    if q & 1:
        sin, cos = w, s
    else:
        sin, cos = s, w
    if q & 2:
        sin = -sin
    if (q + 1) & 2:
        cos = -cos
    return sin, cos


@compiled
def sin_scalar(x: float) -> float:
    """``sin(x)``: :func:`swarmbt.pmath.sin` of one number."""
    return sincos_scalar(x)[0]


@compiled
def cos_scalar(x: float) -> float:
    """``cos(x)``: :func:`swarmbt.pmath.cos` of one number."""
    return sincos_scalar(x)[1]


@compiled
def _atan_nonnegative(t: float) -> float:
    """atan(t) for t >= 0, as the NumPy module's ``_atan_nonnegative``."""
    k = 0
    if t >= _B0:
        k += 1
    if t >= _B1:
        k += 1
    if t >= _B2:
        k += 1
    if t >= _B3:
        k += 1
    num = _RED_A[k] * t
    num -= _RED_B[k]
    den = _RED_D[k] * t
    den += _RED_C[k]
    u = num / den
    if math.isinf(t):
        u = -0.0
    z = u * u
    w = z * z
    s1 = w * AT10
    s1 += AT8
    s1 *= w
    s1 += AT6
    s1 *= w
    s1 += AT4
    s1 *= w
    s1 += AT2
    s1 *= w
    s1 += AT0
    s1 *= z
    s2 = w * AT9
    s2 += AT7
    s2 *= w
    s2 += AT5
    s2 *= w
    s2 += AT3
    s2 *= w
    s2 += AT1
    s2 *= w
    s1 += s2
    s1 *= u
    s1 -= _ATAN_LO[k]
    s1 -= u
    return _ATAN_HI[k] - s1


@compiled
def atan2_scalar(y: float, x: float) -> float:
    """The angle of (x, y) in (−π, π]: :func:`swarmbt.pmath.atan2` of one pair of numbers."""
    ay = abs(y)
    ax = abs(x)
    if ay == 0 and ax == 0:
        t = 0.0
    elif math.isinf(ay) and math.isinf(ax):
        t = 1.0
    else:
        t = ay / ax
    theta = _atan_nonnegative(t)
    if math.copysign(1.0, x) < 0:
        back = theta - _PI_LO
        theta = _PI - back
    return math.copysign(theta, y)


@compiled
def wrap_angle_scalar(a: float) -> float:
    """``a`` in (−π, π]: :func:`swarmbt.pmath.wrap_angle` of one number."""
    turns = rint_scalar(a * _INV_TWO_PI)
    out = a - turns * _TURN_1
    out -= turns * _TURN_2
    out -= turns * _TURN_3
    if out <= -_PI:
        out = out + _TWO_PI
    if out > _PI:
        out = out - _TWO_PI
    return out


@compiled
def hypot_scalar(x: float, y: float) -> float:
    """sqrt(x² + y²), scaled where a square would overflow or underflow: :func:`swarmbt.pmath.hypot`
    of one pair of float64 numbers."""
    out = math.sqrt(x * x + y * y)
    if not (out >= _HYPOT_LO and out <= _HYPOT_HI) and math.isfinite(x) and math.isfinite(y):
        scale = _HYPOT_UNSCALE if (out > _HYPOT_HI or math.isinf(out)) else _HYPOT_SCALE
        xs = x * scale
        ys = y * scale
        out = math.sqrt(xs * xs + ys * ys) / scale
    return out


@compiled
def log_scalar(x: float) -> float:
    """The natural logarithm: :func:`swarmbt.pmath.log` of one number."""
    if not (x > 0 and x < math.inf):
        if x == 0:
            return -math.inf
        if x > 0:
            return x
        return math.nan
    m, e = math.frexp(x)
    if m < _SQRT_HALF:
        m = m * 2.0
        e -= 1
    k = float(e)
    f = m - 1.0
    s = f / (2.0 + f)
    z = s * s
    w = z * z
    r = w * LG6
    r += LG4
    r *= w
    r += LG2
    r *= w
    t2 = w * LG7
    t2 += LG5
    t2 *= w
    t2 += LG3
    t2 *= w
    t2 += LG1
    t2 *= z
    r += t2
    hfsq = 0.5 * f * f
    inner = hfsq + r
    inner *= s
    inner += k * _LN2_LO
    inner = hfsq - inner
    inner -= f
    out = k * _LN2_HI
    return out - inner


# -- compiled loops over flat float64 arrays -----------------------------------------------------------


@compiled
def _sincos_loop(x: F64) -> tuple[F64, F64]:
    s = np.empty(len(x))
    c = np.empty(len(x))
    for i in range(len(x)):
        s[i], c[i] = sincos_scalar(x[i])
    return s, c


@compiled
def _sin_loop(x: F64) -> F64:
    out = np.empty(len(x))
    for i in range(len(x)):
        out[i] = sincos_scalar(x[i])[0]
    return out


@compiled
def _cos_loop(x: F64) -> F64:
    out = np.empty(len(x))
    for i in range(len(x)):
        out[i] = sincos_scalar(x[i])[1]
    return out


@compiled
def _wrap_angle_loop(x: F64) -> F64:
    out = np.empty(len(x))
    for i in range(len(x)):
        out[i] = wrap_angle_scalar(x[i])
    return out


@compiled
def _log_loop(x: F64) -> F64:
    out = np.empty(len(x))
    for i in range(len(x)):
        out[i] = log_scalar(x[i])
    return out


@compiled
def _atan2_loop(y: F64, x: F64) -> F64:
    out = np.empty(len(y))
    for i in range(len(y)):
        out[i] = atan2_scalar(y[i], x[i])
    return out


@compiled
def _hypot_loop(x: F64, y: F64) -> F64:
    out = np.empty(len(x))
    for i in range(len(x)):
        out[i] = hypot_scalar(x[i], y[i])
    return out


def _unary(loop: Callable[[F64], F64]) -> Callable[[ArrayLike], F64]:
    def twin(x: ArrayLike) -> F64:
        return loop(flat_f64(x)).reshape(np.shape(x))

    return twin


def _binary(loop: Callable[[F64, F64], F64]) -> Callable[[ArrayLike, ArrayLike], F64]:
    def twin(a: ArrayLike, b: ArrayLike) -> F64:
        aa, bb = np.broadcast_arrays(np.asarray(a, dtype=np.float64), np.asarray(b, dtype=np.float64))
        return loop(flat_f64(aa), flat_f64(bb)).reshape(aa.shape)

    return twin


def _sincos_compiled(x: ArrayLike) -> tuple[F64, F64]:
    s, c = _sincos_loop(flat_f64(x))
    shape = np.shape(x)
    return s.reshape(shape), c.reshape(shape)


_sin_compiled = _unary(_sin_loop)
_cos_compiled = _unary(_cos_loop)
_wrap_angle_compiled = _unary(_wrap_angle_loop)
_log_compiled = _unary(_log_loop)
_atan2_compiled = _binary(_atan2_loop)
_hypot_float64 = _binary(_hypot_loop)


def _hypot_compiled(x: ArrayLike, y: ArrayLike) -> NDArray[np.floating]:
    """The compiled loop for float64 results; other precisions go to the NumPy module, whose
    result is in the inputs' precision."""
    if np.result_type(np.asarray(x), np.asarray(y)) != np.float64:
        return _np_pmath.hypot(x, y)
    return _hypot_float64(x, y)


sin_reference = _np_pmath.sin
cos_reference = _np_pmath.cos
sincos_reference = _np_pmath.sincos
atan2_reference = _np_pmath.atan2
wrap_angle_reference = _np_pmath.wrap_angle
hypot_reference = _np_pmath.hypot
log_reference = _np_pmath.log

sin = choose(sin_reference, _sin_compiled)
cos = choose(cos_reference, _cos_compiled)
sincos = choose(sincos_reference, _sincos_compiled)
atan2 = choose(atan2_reference, _atan2_compiled)
wrap_angle = choose(wrap_angle_reference, _wrap_angle_compiled)
hypot = choose(hypot_reference, _hypot_compiled)
log = choose(log_reference, _log_compiled)

__all__ = [
    "atan2",
    "atan2_reference",
    "atan2_scalar",
    "cos",
    "cos_reference",
    "cos_scalar",
    "hypot",
    "hypot_reference",
    "hypot_scalar",
    "log",
    "log_reference",
    "log_scalar",
    "rint_scalar",
    "sin",
    "sin_reference",
    "sin_scalar",
    "sincos",
    "sincos_reference",
    "sincos_scalar",
    "wrap_angle",
    "wrap_angle_reference",
    "wrap_angle_scalar",
]
