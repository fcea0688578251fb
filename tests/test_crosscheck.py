"""Bias ``none``, tension 1, against the ``splines`` package and the textbook matrix.

``splines.CatmullRom(alpha=...)`` stores each segment in the power basis of the
normalised segment parameter (highest power first), which is our ``s``; its
tangents are in the global knot parameter and it scales them by the knot
interval itself, as the specification asks of ``centripetal`` and ``chordal``.
"""

from __future__ import annotations

import numpy as np
import pytest
import splines
from hypothesis import assume, given, settings
from hypothesis import strategies as st

import spline

ALPHAS = {"catmull-rom": 0.0, "centripetal": 0.5, "chordal": 1.0}
# unequal chords: 4, sqrt 2, 3, sqrt 17, sqrt 4.25, about 1.1
UNEQUAL = [[0, 0], [4, 0], [5, 1], [5, 4], [1, 3], [0.5, 1]]


def power_basis(seg: np.ndarray) -> np.ndarray:
    """``(k, 4, 2)`` coefficients ``a0..a3`` from the Bezier control points."""
    b0, b1, b2, b3 = seg[:, 0], seg[:, 1], seg[:, 2], seg[:, 3]
    return np.stack([b0, 3 * (b1 - b0), 3 * (b0 - 2 * b1 + b2), -b0 + 3 * b1 - 3 * b2 + b3], axis=1)


def at(seg: np.ndarray, s: np.ndarray) -> np.ndarray:
    """Points ``(k, m, 2)`` at segment parameters ``s`` ``(m,)``."""
    a = power_basis(seg)
    return np.einsum("mj,kjd->kmd", s[:, None] ** np.arange(4), a)


def reference_closed(p: np.ndarray, alpha: float) -> splines.CatmullRom:
    return splines.CatmullRom(p, alpha=alpha, endconditions="closed")


def check_closed(p: np.ndarray, tangents: str) -> None:
    ref = reference_closed(p, ALPHAS[tangents])
    c = spline.build(p, closed=True, tangents=tangents, bias="none", tension=1)
    size = np.abs(p).max()
    want = np.asarray(ref.segments, dtype=float)[:, ::-1]
    np.testing.assert_allclose(power_basis(c.segments), want, rtol=1e-12, atol=1e-12 * size)
    # and positions at matching parameters t = grid[i] + s (grid[i+1] - grid[i])
    s = np.array([0.0, 0.1, 1 / 3, 0.5, 0.77, 1.0])
    grid = np.asarray(ref.grid, dtype=float)
    t = grid[:-1, None] + s[None, :] * np.diff(grid)[:, None]
    t[-1, -1] = grid[-1]  # the end of the last segment, exactly
    theirs = np.asarray(ref.evaluate(t.ravel()), dtype=float).reshape(len(p), len(s), 2)
    np.testing.assert_allclose(at(c.segments, s), theirs, rtol=1e-12, atol=1e-12 * size)


@pytest.mark.parametrize("tangents", list(ALPHAS))
def test_closed_unequal_chords_match_splines(tangents: str) -> None:
    check_closed(np.array(UNEQUAL, dtype=float), tangents)


def test_knot_intervals_really_differ() -> None:
    # guard: the grids differ, so a wrong alpha would fail the comparison above
    p = np.array(UNEQUAL, dtype=float)
    grids = [np.diff(reference_closed(p, a).grid) for a in ALPHAS.values()]
    assert np.ptp(grids[1]) > 0.5 and np.ptp(grids[2]) > 2
    cen = spline.build(p, closed=True, tangents="centripetal", bias="none").segments
    cho = spline.build(p, closed=True, tangents="chordal", bias="none").segments
    assert np.abs(cen - cho).max() > 0.05


coord = st.integers(-(10**5), 10**5).map(lambda v: v / 1e3)


@settings(max_examples=40, deadline=None)
@given(
    st.lists(st.tuples(coord, coord), min_size=3, max_size=10, unique=True),
    st.sampled_from(list(ALPHAS)),
)
def test_closed_random_points_match_splines(raw: list, tangents: str) -> None:
    p = np.array(raw, dtype=float)
    h = np.hypot(*(np.roll(p, -1, axis=0) - p).T)
    assume(h.min() > 1e-2 * h.max())  # knot intervals of comparable size
    check_closed(p, tangents)


@pytest.mark.parametrize("tangents", list(ALPHAS))
def test_open_interior_matches_splines_with_our_end_tangents(tangents: str) -> None:
    # splines' own open ends differ (its 'natural' sets B'' = 0); clamp it to our
    # parabola end tangents, converted to its global parameter (divide by the interval)
    p = np.array(UNEQUAL, dtype=float)
    c = spline.build(p, tangents=tangents, bias="none", tension=1)
    u = np.hypot(*np.diff(p, axis=0).T) ** ALPHAS[tangents]
    start = 3 * (c.segments[0, 1] - c.segments[0, 0]) / u[0]
    end = 3 * (c.segments[-1, 3] - c.segments[-1, 2]) / u[-1]
    ref = splines.CatmullRom(
        p, alpha=ALPHAS[tangents], endconditions=(start.tolist(), end.tolist())
    )
    want = np.asarray(ref.segments, dtype=float)[:, ::-1]
    np.testing.assert_allclose(power_basis(c.segments), want, rtol=1e-12, atol=1e-12 * 5)


def test_open_parabola_end_by_hand_for_centripetal() -> None:
    # the end rule uses the segment-local arriving tangent of segment 0:
    # m_0 = 2 (P1 - P0) - m'_1, m'_1 = u_0 g_1
    p = np.array(UNEQUAL, dtype=float)
    c = spline.build(p, tangents="centripetal", bias="none", tension=1)
    arriving = 3 * (c.segments[0, 3] - c.segments[0, 2])
    np.testing.assert_allclose(
        3 * (c.segments[0, 1] - c.segments[0, 0]), 2 * (p[1] - p[0]) - arriving
    )


# the textbook uniform Catmull-Rom: P(s) = 1/2 [1 s s^2 s^3] M [P_{i-1} P_i P_{i+1} P_{i+2}]
TEXTBOOK = 0.5 * np.array(
    [[0, 2, 0, 0], [-1, 0, 1, 0], [2, -5, 4, -1], [-1, 3, -3, 1]], dtype=float
)


@pytest.mark.parametrize("closed", [True, False])
def test_uniform_catmull_rom_matches_the_textbook_matrix(closed: bool) -> None:
    p = np.array(UNEQUAL, dtype=float)
    n = len(p)
    c = spline.build(p, closed=closed, tangents="catmull-rom", bias="none", tension=1)
    s = np.linspace(0, 1, 7)
    basis = (s[:, None] ** np.arange(4)) @ TEXTBOOK
    got = at(c.segments, s)
    inner = range(n) if closed else range(1, n - 2)  # open: segments with both neighbours
    for i in inner:
        window = p[[(i - 1) % n, i, (i + 1) % n, (i + 2) % n]]
        np.testing.assert_allclose(got[i], basis @ window, rtol=1e-13, atol=1e-13 * 5)
