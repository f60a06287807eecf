"""Portable math: functions that give the same bits on every CPU.

Why this module exists. NumPy's ``sin``, ``cos``, ``arctan2``, ``log``… are not the same function on
every machine: on a CPU with FMA, glibc's libm picks FMA-built variants at load time, and on an
AVX-512 CPU NumPy calls its own SIMD implementations instead of libm. They differ in the last bit
for some inputs, and one last bit is enough for a swarm to take another path (the sweeper's line is
chaotic). The basic operations, by contrast -- ``+ - * /``, ``sqrt``, comparisons, ``rint``,
``frexp``, ``copysign`` -- are correctly rounded by IEEE 754 and give the same bits everywhere, and
NumPy never fuses two of its ufunc calls into one multiply-add.

So every function here is built from those basic operations only: argument reduction and the
minimax polynomials of fdlibm (Sun's freely distributable libm, whose coefficients are published
constants), evaluated one NumPy ufunc at a time. Each result is within about one unit in the last
place of the true value (tested against ``math`` on millions of inputs), and, above all, the same
on every machine, process and batch size. Anything that decides a trajectory -- headings,
bearings, the clock force, steering -- calls these and never ``np.sin`` & co.

Domain. ``sin``/``cos`` reduce their argument by π/2 in three exact-ish parts, accurate for
|x| < 2**20 · π/2 (far beyond any heading); beyond that they are still deterministic, but lose
accuracy. ``atan2`` and ``log`` have no such limit.

The functions take array-likes and return float64 arrays (a 0-d input gives a 0-d array).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

F64 = NDArray[np.float64]

# -- sin and cos (fdlibm k_sin.c, k_cos.c; reduction after e_rem_pio2.c) ---------------------------

_INV_PIO2 = 6.36619772367581382433e-01  # 2/π
_PIO2_1 = 1.57079632673412561417e00  # first 33 bits of π/2: n · _PIO2_1 is exact for |n| < 2**20
_PIO2_2 = 6.07710050630396597660e-11  # next 33 bits
_PIO2_3 = 2.02226624879595063154e-21  # π/2 − _PIO2_1 − _PIO2_2, rounded

_S = (  # sin(r) = r + r³·(S1 + r²·(S2 + …)) on [−π/4, π/4]
    -1.66666666666666324348e-01,
    8.33333333332248946124e-03,
    -1.98412698298579493134e-04,
    2.75573137070700676789e-06,
    -2.50507602534068634195e-08,
    1.58969099521155010221e-10,
)
_C = (  # cos(r) = 1 − r²/2 + r⁴·(C1 + r²·(C2 + …)) on [−π/4, π/4]
    4.16666666666666019037e-02,
    -1.38888888888741095749e-03,
    2.48015872894767294178e-05,
    -2.75573143513906633035e-07,
    2.08757232129817482790e-09,
    -1.13596475577881948265e-11,
)


def _horner(z: F64, coeffs: tuple[float, ...]) -> F64:
    """c0 + z·(c1 + z·(c2 + …)), one ufunc per operation, in place."""
    acc = np.multiply(z, coeffs[-1])
    for c in coeffs[-2:0:-1]:
        acc += c
        acc *= z
    acc += coeffs[0]
    return acc


def _reduce(x: F64) -> tuple[F64, NDArray[np.int64]]:
    """r and n with x = n·π/2 + r, |r| <= π/4 (about), n as an integer."""
    n = np.multiply(x, _INV_PIO2)
    np.rint(n, out=n)
    r = np.multiply(n, _PIO2_1)
    np.subtract(x, r, out=r)
    r -= n * _PIO2_2
    r -= n * _PIO2_3
    return r, n.astype(np.int64)


def _kernels(r: F64) -> tuple[F64, F64]:
    """sin(r) and cos(r) for |r| <= π/4."""
    z = r * r
    s = _horner(z, _S)
    s *= z * r
    s += r  # r + r³·(S1 + z·(…))
    c = _horner(z, _C)  # C1 + z·(C2 + …)
    c *= z
    c *= z  # z²·(C1 + …)
    hz = z * 0.5
    w = 1.0 - hz
    # cos = w + (((1 − w) − hz) + z²·P): the rounding of w recovered, as fdlibm does
    tail = np.subtract(1.0, w)
    tail -= hz
    tail += c
    w += tail
    return s, w


def _array(x: ArrayLike) -> F64:
    """``x`` as a float64 array of at least one dimension (the in-place steps need one); callers
    reshape results to ``np.shape(x)``."""
    return np.atleast_1d(np.asarray(x, dtype=np.float64))


def sincos(x: ArrayLike) -> tuple[F64, F64]:
    """``(sin(x), cos(x))`` from one argument reduction: cheaper than two calls."""
    a = _array(x)
    r, n = _reduce(a)
    s, c = _kernels(r)
    odd = (n & 1).astype(bool)
    sin = np.where(odd, c, s)
    cos = np.where(odd, s, c)
    # quadrant q = n mod 4: sin is (s, c, −s, −c), cos is (c, −s, −c, s)
    np.negative(sin, out=sin, where=(n & 2).astype(bool))
    np.negative(cos, out=cos, where=((n + 1) & 2).astype(bool))
    shape = np.shape(x)
    return sin.reshape(shape), cos.reshape(shape)


def sin(x: ArrayLike) -> F64:
    """sin(x), the same bits on every CPU."""
    return sincos(x)[0]


def cos(x: ArrayLike) -> F64:
    """cos(x), the same bits on every CPU."""
    return sincos(x)[1]


# -- atan2 (fdlibm s_atan.c, e_atan2.c) ---------------------------------------------------------------

_AT = (  # atan(t) = t − t·(t²·(aT0 + t⁴·(aT2 + …)) + t⁴·(aT1 + t⁴·(aT3 + …))) for |t| < 7/16
    3.33333333333329318027e-01,
    -1.99999999998764832476e-01,
    1.42857142725034663711e-01,
    -1.11111104054623557880e-01,
    9.09088713343650656196e-02,
    -7.69187620504482999495e-02,
    6.66107313738753120669e-02,
    -5.83357013379057348645e-02,
    4.97687799461593236017e-02,
    -3.65315727442169155270e-02,
    1.62858201153657823623e-02,
)
_AT_EVEN = _AT[0::2]
_AT_ODD = _AT[1::2]
# Reduction of t >= 0 to |t'| < 7/16: t' = (A·t − B) / (C + D·t) with atan(t) = hi + lo + atan(t'),
# by fdlibm's breakpoints 7/16, 11/16, 19/16, 39/16. Row 0 is the identity (no reduction).
_BREAKS = (7.0 / 16.0, 11.0 / 16.0, 19.0 / 16.0, 39.0 / 16.0)
_RED_A = np.array([1.0, 2.0, 1.0, 1.0, 0.0])
_RED_B = np.array([0.0, 1.0, 1.0, 1.5, 1.0])
_RED_C = np.array([1.0, 2.0, 1.0, 1.0, 0.0])
_RED_D = np.array([0.0, 1.0, 1.0, 1.5, 1.0])
_ATAN_HI = np.array([0.0, 4.63647609000806093515e-01, 7.85398163397448278999e-01,
                     9.82793723247329054082e-01, 1.57079632679489655800e00])
_ATAN_LO = np.array([0.0, 2.26987774529616870924e-17, 3.06161699786838301793e-17,
                     1.39033110312309984516e-17, 6.12323399573676603587e-17])
_PI = 3.1415926535897931160e00
_PI_LO = 1.2246467991473531772e-16  # π − _PI


def _atan_nonnegative(t: F64) -> F64:
    """atan(t) for t >= 0 (inf gives π/2; NaN stays NaN)."""
    k = (t >= _BREAKS[0]).astype(np.intp)
    for b in _BREAKS[1:]:
        k += t >= b
    with np.errstate(invalid="ignore"):  # t = inf: (0·inf − 1)/(0 + inf) is NaN; fixed below
        num = _RED_A.take(k)
        num *= t
        num -= _RED_B.take(k)
        den = _RED_D.take(k)
        den *= t
        den += _RED_C.take(k)
        u = np.divide(num, den, out=num)
    inf = np.isinf(t)
    if inf.any():
        u = np.where(inf, -0.0, u)
    z = u * u
    w = z * z
    s1 = _horner(w, _AT_EVEN)
    s1 *= z
    s2 = _horner(w, _AT_ODD)
    s2 *= w
    s1 += s2
    s1 *= u  # u·(s1 + s2)
    s1 -= _ATAN_LO.take(k)
    s1 -= u
    hi = _ATAN_HI.take(k)
    hi -= s1  # hi − ((u·(s1 + s2) − lo) − u)
    return hi


def atan2(y: ArrayLike, x: ArrayLike) -> F64:
    """The angle of (x, y) in (−π, π], as C's ``atan2`` (signed zeros and infinities included),
    the same bits on every CPU."""
    yy, xx = np.broadcast_arrays(_array(y), _array(x))
    ay = np.abs(yy)
    ax = np.abs(xx)
    with np.errstate(divide="ignore", invalid="ignore"):
        t = ay / ax
    both_zero = (ay == 0) & (ax == 0)
    both_inf = np.isinf(ay) & np.isinf(ax)
    if both_zero.any() or both_inf.any():
        t = np.where(both_zero, 0.0, np.where(both_inf, 1.0, t))
    theta = _atan_nonnegative(t)
    left = np.signbit(xx)
    if left.any():
        # π − θ as fdlibm writes it: π_hi − (θ − π_lo)
        back = np.subtract(theta, _PI_LO)
        np.subtract(_PI, back, out=back)
        theta = np.where(left, back, theta)
    out: F64 = np.copysign(theta, yy)
    return out.reshape(np.broadcast_shapes(np.shape(y), np.shape(x)))


# -- log (fdlibm e_log.c) -------------------------------------------------------------------------------

_LN2_HI = 6.93147180369123816490e-01
_LN2_LO = 1.90821492927058770002e-10
_LG_ODD = (6.666666666666735130e-01, 2.857142874366239149e-01, 1.818357216161805012e-01, 1.479819860511658591e-01)
_LG_EVEN = (3.999999999940941908e-01, 2.222219843214978396e-01, 1.531383769920937332e-01)
_SQRT_HALF = 0.70710678118654752440


def log(x: ArrayLike) -> F64:
    """The natural logarithm (0 gives −inf, negatives and NaN give NaN, inf gives inf), the same
    bits on every CPU."""
    a = _array(x)
    ordinary = (a > 0) & (a < np.inf)
    if not ordinary.all():
        with np.errstate(divide="ignore", invalid="ignore"):
            special = np.where(a == 0, -np.inf, np.where(a > 0, a, np.nan))
        return np.where(ordinary, log(np.where(ordinary, a, 1.0)), special).reshape(np.shape(x))
    m, e = np.frexp(a)  # a = m · 2**e, m in [0.5, 1): exact
    small = m < _SQRT_HALF
    m = np.where(small, m * 2.0, m)  # m in [√½, √2)
    k = (e - small).astype(np.float64)
    f = m - 1.0
    s = f / (2.0 + f)
    z = s * s
    w = z * z
    r = _horner(w, _LG_EVEN)
    r *= w
    t2 = _horner(w, _LG_ODD)
    t2 *= z
    r += t2
    hfsq = 0.5 * f * f
    inner = np.add(hfsq, r)
    inner *= s
    inner += k * _LN2_LO
    np.subtract(hfsq, inner, out=inner)
    inner -= f
    out = k * _LN2_HI
    out -= inner  # k·ln2_hi − ((hfsq − (s·(hfsq + R) + k·ln2_lo)) − f)
    return out.reshape(np.shape(x))


# -- compositions of basic operations -------------------------------------------------------------


_HYPOT_SAFE = (2.0**-450, 2.0**450)  # results in here had no square overflow or underflow
_HYPOT_SCALE = 2.0**600  # a power of two: scaling by it is exact


def hypot(x: ArrayLike, y: ArrayLike) -> NDArray[np.floating]:
    """sqrt(x² + y²) in the inputs' precision, from basic operations only (libm's ``hypot`` is not
    the same to the bit everywhere). Where a square would overflow or underflow, the inputs are
    first scaled by a power of two, which is exact: elsewhere that gives the same bits as no
    scaling, so the result is one function, not two."""
    xx = np.atleast_1d(np.asarray(x))
    yy = np.atleast_1d(np.asarray(y))
    with np.errstate(over="ignore", under="ignore"):
        out = np.multiply(xx, xx)
        out += yy * yy
        np.sqrt(out, out=out)
        lo, hi = (np.asarray(v, dtype=out.dtype) for v in _HYPOT_SAFE)
        if out.dtype == np.float64 and not ((out >= lo) & (out <= hi)).all():
            fix = ~((out >= lo) & (out <= hi)) & (np.isfinite(xx) & np.isfinite(yy))
            if fix.any():
                xb, yb = np.broadcast_arrays(xx, yy)
                big = (out[fix] > hi) | np.isinf(out[fix])
                scale = np.where(big, 1.0 / _HYPOT_SCALE, _HYPOT_SCALE)
                xs, ys = xb[fix] * scale, yb[fix] * scale
                out[fix] = np.sqrt(xs * xs + ys * ys) / scale
    return out.reshape(np.broadcast_shapes(np.shape(x), np.shape(y)))


def wrap_angle(a: ArrayLike) -> F64:
    """Angles in (−π, π]: ``a`` less the whole turns ``2π · round(a / 2π)`` it holds (one exact
    rounding step for |a| < 2**20 · π)."""
    v = _array(a)
    turns = np.multiply(v, 1.0 / (2.0 * _PI))
    np.rint(turns, out=turns)
    out = turns * (2.0 * _PIO2_1 * 2.0)
    np.subtract(v, out, out=out)
    out -= turns * (4.0 * _PIO2_2)
    out -= turns * (4.0 * _PIO2_3)
    out = np.where(out <= -_PI, out + 2.0 * _PI, out)
    return np.where(out > _PI, out - 2.0 * _PI, out).reshape(np.shape(a))


# -- sums in one fixed order ------------------------------------------------------------------------


def column_sums(columns: NDArray[np.float64]) -> F64:
    """Sum of each column of ``columns`` (…, n, k) down its second-last axis, in one fixed order.

    The order is pairwise, as NumPy's own ``add.reduce`` of a contiguous row of n values: below 8
    values one by one from +0.0; up to 128 in eight lanes (lane l adds values l, l + 8, …),
    combined as ((l0 + l1) + (l2 + l3)) + ((l4 + l5) + (l6 + l7)), then the last n % 8 one by one;
    above 128 the two halves' sums (the first of n // 2 rounded down to a multiple of 8) added.
    Unlike ``add.reduce``, whose loop NumPy may choose per CPU, this is written here once, one
    operation on whole rows of ``columns`` at a time (one number per column: quick for many
    columns), so every machine adds the same numbers in the same order.
    """
    n = columns.shape[-2]
    if columns.ndim == 2 and columns.shape[1] <= _FEW_COLUMNS:
        # a robot ticked alone: the same additions on Python floats (IEEE doubles, one rounding
        # each, as NumPy's), without a dozen ufunc calls on one number each
        return np.array([_pairwise(col) for col in columns.T.tolist()], dtype=np.float64)
    if n < 8:
        total: F64 = np.zeros(columns.shape[:-2] + columns.shape[-1:])
        for i in range(n):
            total += columns[..., i, :]
        return total
    if n > 128:
        half = n // 2
        half -= half % 8
        return column_sums(columns[..., :half, :]) + column_sums(columns[..., half:, :])
    full = n - n % 8
    lanes = columns[..., 0:8, :] + columns[..., 8:16, :] if full >= 16 else columns[..., 0:8, :].copy()
    for block in range(16, full, 8):
        lanes += columns[..., block : block + 8, :]
    pairs = lanes[..., 0::2, :] + lanes[..., 1::2, :]
    quads = pairs[..., 0::2, :] + pairs[..., 1::2, :]
    total = quads[..., 0, :] + quads[..., 1, :]
    for i in range(full, n):
        total += columns[..., i, :]
    total += 0.0  # a sum of negative zeros is +0.0, as if started from +0.0
    return total


_FEW_COLUMNS = 2  # up to this many columns, Python floats are quicker than whole-row operations


def _pairwise(values: list[float]) -> float:
    """:func:`column_sums` of one column, as Python floats."""
    n = len(values)
    if n < 8:
        total = 0.0
        for v in values:
            total += v
        return total
    if n > 128:
        half = n // 2
        half -= half % 8
        return _pairwise(values[:half]) + _pairwise(values[half:])
    full = n - n % 8
    l0, l1, l2, l3, l4, l5, l6, l7 = values[:8]
    for b in range(8, full, 8):
        l0 += values[b]
        l1 += values[b + 1]
        l2 += values[b + 2]
        l3 += values[b + 3]
        l4 += values[b + 4]
        l5 += values[b + 5]
        l6 += values[b + 6]
        l7 += values[b + 7]
    total = ((l0 + l1) + (l2 + l3)) + ((l4 + l5) + (l6 + l7))
    for v in values[full:]:
        total += v
    return total + 0.0


def row_sums(values: ArrayLike) -> F64:
    """Sum of each row of a 2-d array along its last axis, in :func:`column_sums`' order."""
    v = np.asarray(values, dtype=np.float64)
    return column_sums(np.ascontiguousarray(v.T))
