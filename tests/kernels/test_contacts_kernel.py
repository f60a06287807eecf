"""The contact kernels: the compiled twins give the references' bits on random capsules (segments of
zero and subnormal length among them, discs as zero-length capsules), robots on capsules' ends and
surfaces and at non-finite positions, and the sensor's and the governor's use of the contacts."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from swarmbt import pmath
from swarmbt.kernels import contacts

COORD = st.one_of(st.floats(-2.0, 2.0), st.sampled_from([0.0, -0.0, 0.5, -0.5, 5e-324, 1e-310, np.nan, np.inf]))
# capsule ends: B is A plus a short (zero, subnormal, tiny or ordinary) offset
OFFSET = st.sampled_from([0.0, -0.0, 5e-324, -2e-320, 1e-300, 1e-160, 0.3, -0.7])


def _same(a: np.ndarray, b: np.ndarray) -> None:
    assert a.dtype == b.dtype and a.shape == b.shape
    if a.dtype.kind == "f":
        np.testing.assert_array_equal(np.isnan(a), np.isnan(b))
        ok = ~np.isnan(a)
        np.testing.assert_array_equal(a[ok].view(np.int64), b[ok].view(np.int64))  # signs of zero too
    else:
        np.testing.assert_array_equal(a, b)


def _capsules(data: st.DataObject, m: int) -> tuple[np.ndarray, ...]:
    ax = data.draw(hnp.arrays(np.float64, m, elements=st.floats(-1.5, 1.5)))
    ay = data.draw(hnp.arrays(np.float64, m, elements=st.floats(-1.5, 1.5)))
    bx = ax + data.draw(hnp.arrays(np.float64, m, elements=OFFSET))
    by = ay + data.draw(hnp.arrays(np.float64, m, elements=OFFSET))
    hw = data.draw(hnp.arrays(np.float64, m, elements=st.sampled_from([0.0, 0.01, 0.05, 0.2])))
    return ax, ay, bx, by, hw


@settings(max_examples=150, deadline=None)
@given(st.integers(0, 30), st.integers(1, 6), st.integers(1, 4), st.integers(1, 4), st.data())
def test_capsule_contacts_twin_is_the_reference(robots: int, m: int, nx: int, ny: int, data: st.DataObject) -> None:
    x = data.draw(hnp.arrays(np.float64, robots, elements=COORD))
    y = data.draw(hnp.arrays(np.float64, robots, elements=COORD))
    caps = _capsules(data, m)
    cells = nx * ny
    lists = [np.sort(data.draw(st.lists(st.integers(0, m - 1), max_size=m, unique=True))) for _ in range(cells)]
    ptr = np.zeros(cells + 1, dtype=np.intp)
    np.cumsum([len(v) for v in lists], out=ptr[1:])
    table = np.concatenate(lists).astype(np.intp) if ptr[-1] else np.zeros(0, dtype=np.intp)
    reach = data.draw(st.sampled_from([0.0, 0.1, 0.35, 3.0]))
    args = (x, y, -2.0, -2.0, 4.0 / max(nx, ny), nx, ny, ptr, table, *caps, reach)
    with np.errstate(invalid="ignore", over="ignore"):
        want = contacts.capsule_contacts_reference(*args)
    got = contacts._capsule_contacts_compiled(*args)
    for a, b in zip(got, want, strict=True):
        _same(a, b)


@settings(max_examples=150, deadline=None)
@given(st.integers(1, 12), st.integers(0, 25), st.data())
def test_contact_flags_and_caps_twins_are_the_references(m: int, pairs: int, data: st.DataObject) -> None:
    sin_h, cos_h = pmath.sincos(data.draw(hnp.arrays(np.float64, m, elements=st.floats(-np.pi, np.pi))))
    rows = np.sort(data.draw(hnp.arrays(np.intp, pairs, elements=st.integers(0, m - 1))))
    dx = data.draw(hnp.arrays(np.float64, pairs, elements=COORD))
    dy = data.draw(hnp.arrays(np.float64, pairs, elements=COORD))
    norm = np.sqrt(dx * dx + dy * dy)
    surface = norm - data.draw(hnp.arrays(np.float64, pairs, elements=st.sampled_from([0.0, 0.05, 0.1, 0.5])))
    cap = data.draw(hnp.arrays(np.float64, m, elements=st.sampled_from([0.0, 0.02, 0.1, np.inf, np.nan])))
    cone = float(pmath.cos(np.pi / 4))
    with np.errstate(invalid="ignore", over="ignore", divide="ignore"):
        want_ahead = contacts.contacts_ahead_reference(rows, dx, dy, norm, surface, cos_h, sin_h, 0.07, cone, m)
        want_cap = contacts.contact_speed_caps_reference(cap, rows, dx, dy, norm, surface, cos_h, sin_h, 0.035)
    _same(contacts._contacts_ahead_compiled(rows, dx, dy, norm, surface, cos_h, sin_h, 0.07, cone, m), want_ahead)
    _same(contacts._contact_speed_caps_compiled(cap, rows, dx, dy, norm, surface, cos_h, sin_h, 0.035), want_cap)
