"""``spline.build``: the point ladder, every error, and the curve's invariants.

Golden values are hand computations (written next to them); properties are
checked with hypothesis against transformations computed in the test.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

import spline
from spline.builder.bias import COLLINEAR

HEURISTICS = ["catmull-rom", "centripetal", "chordal", "bisector"]
MODES = ["natural", "none", "manual"]


def bernstein(seg: np.ndarray, s: np.ndarray) -> np.ndarray:
    """Points ``(k, m, 2)`` of Bezier segments ``(k, 4, 2)`` at ``s`` ``(m,)``."""
    u = 1.0 - s
    w = np.stack([u**3, 3 * u * u * s, 3 * u * s * s, s**3], axis=1)
    return np.einsum("mj,kjd->kmd", w, seg)


# --- the point ladder ---------------------------------------------------------------


@pytest.mark.parametrize("closed", [False, True])
@pytest.mark.parametrize("points", [[], np.empty((0, 2)), [[1.0, 2.0]]])
def test_zero_and_one_point_are_errors(points: object, closed: bool) -> None:
    n = len(points)  # type: ignore[arg-type]
    with pytest.raises(spline.SplineError, match=rf"^`points` needs at least 2 points, got {n}$"):
        spline.build(points, closed=closed)  # type: ignore[arg-type]


@pytest.mark.parametrize("bias", MODES)
@pytest.mark.parametrize("tangents", HEURISTICS)
def test_two_points_open_is_the_straight_line(bias: str, tangents: str) -> None:
    # chord (3, 4), |C| = 5: every mode gives |m| = 5 along the chord (natural:
    # degenerate 5/2 times tension 2; none: the chord times 1; manual: (1 +- 0) 5),
    # so the control points sit at thirds.
    c = spline.build([[0, 0], [3, 4]], tangents=tangents, bias=bias)
    np.testing.assert_allclose(c.segments, [[[0, 0], [1, 4 / 3], [2, 8 / 3], [3, 4]]], atol=1e-15)
    assert c.case.tolist() == [0] and c.kind.tolist() == [COLLINEAR]


def test_two_points_closed_is_an_error() -> None:
    msg = r"^`points` needs at least 3 distinct points for a closed curve, got 2$"
    with pytest.raises(spline.SplineError, match=msg):
        spline.build([[0, 0], [1, 1]], closed=True)


def test_three_points_open_natural() -> None:
    # T_1 = (P2 - P0)/2 = (1, 0); parabola ends m_0 = 2(P1 - P0) - T_1 = (1, 2),
    # m_2 = 2(P2 - P1) - T_1 = (1, -2).  Segment 0: x(1, 2) + y(1, 0) = (1, 1):
    # x = y = 1/2, m = (1/2, 1), (1/2, 0), tension 2: c1 = (1/3, 2/3), c2 = (2/3, 1).
    # Segment 1 is the mirror image.
    c = spline.build([[0, 0], [1, 1], [2, 0]])
    want = [
        [[0, 0], [1 / 3, 2 / 3], [2 / 3, 1], [1, 1]],
        [[1, 1], [4 / 3, 1], [5 / 3, 2 / 3], [2, 0]],
    ]
    np.testing.assert_allclose(c.segments, want, atol=1e-15)
    assert c.case.tolist() == [1, 1] and c.start.tolist() == [0, 1]


def test_three_points_open_end_segments_do_not_depend_on_the_mode() -> None:
    # The parabola rule gives C_0 = (m_0 + T_1)/2, so the natural solve is always
    # x = y = 1/2: natural at tension 2 equals none at tension 1 on end segments.
    # Points (0,0), (1,2), (4,0): T_1 = (2, 0), m_0 = (0, 4), m_2 = (4, -4);
    # c1 = (0, 4/3), c2 = (1, 2) - (2, 0)/3; c1' = (1, 2) + (2, 0)/3, c2' = (4, 0) - (4, -4)/3.
    want = [[[0, 0], [0, 4 / 3], [1 / 3, 2], [1, 2]], [[1, 2], [5 / 3, 2], [8 / 3, 4 / 3], [4, 0]]]
    for bias in ("natural", "none"):
        c = spline.build([[0, 0], [1, 2], [4, 0]], bias=bias)
        np.testing.assert_allclose(c.segments, want, atol=1e-15)


def test_three_points_closed_natural_and_none() -> None:
    # T_0 = (P1 - P2)/2 = (1, -1), T_1 = (P2 - P0)/2 = (0, 1), T_2 = (P0 - P1)/2 = (-1, 0).
    # Segment 0: x(1, -1) + y(0, 1) = (2, 0): x = y = 2, tension 2: c1 = (4/3, -4/3),
    # c2 = (2, 0) - 2 (0, 2)/3.  Segments 1, 2 likewise (x = y = 2 each).
    p = [[0, 0], [2, 0], [0, 2]]
    c = spline.build(p, closed=True)
    want = [
        [[0, 0], [4 / 3, -4 / 3], [2, -4 / 3], [2, 0]],
        [[2, 0], [2, 4 / 3], [4 / 3, 2], [0, 2]],
        [[0, 2], [-4 / 3, 2], [-4 / 3, 4 / 3], [0, 0]],
    ]
    np.testing.assert_allclose(c.segments, want, atol=1e-15)
    assert c.case.tolist() == [1, 1, 1] and c.end.tolist() == [1, 2, 0]
    # none, tension 1: c1 = P_i + T_i/3, c2 = P_j - T_j/3
    plain = spline.build(p, closed=True, bias="none")
    want = [
        [[0, 0], [1 / 3, -1 / 3], [2, -1 / 3], [2, 0]],
        [[2, 0], [2, 1 / 3], [1 / 3, 2], [0, 2]],
        [[0, 2], [-1 / 3, 2], [-1 / 3, 1 / 3], [0, 0]],
    ]
    np.testing.assert_allclose(plain.segments, want, atol=1e-15)


FOUR = [[0, 0], [1, 1], [3, 1], [4, 0]]
# T_1 = (1.5, 0.5), T_2 = (1.5, -0.5); ends m_0 = (0.5, 1.5), m_3 = (0.5, -1.5).
# Segment 1: x(1.5, 0.5) + y(1.5, -0.5) = (2, 0): x = y = 2/3, m = (1, 1/3), (1, -1/3);
# tension 2: c1 = (1, 1) + (2, 2/3)/3 = (5/3, 11/9), c2 = (3, 1) - (2, -2/3)/3 = (7/3, 11/9).
# Segment 0: x(0.5, 1.5) + y(1.5, 0.5) = (1, 1): x = y = 1/2, c1 = (1/6, 1/2), c2 = (1/2, 5/6).
FOUR_NATURAL = [
    [[0, 0], [1 / 6, 1 / 2], [1 / 2, 5 / 6], [1, 1]],
    [[1, 1], [5 / 3, 11 / 9], [7 / 3, 11 / 9], [3, 1]],
    [[3, 1], [7 / 2, 5 / 6], [23 / 6, 1 / 2], [4, 0]],
]


def test_four_points_open_natural_none_and_paper_ends() -> None:
    np.testing.assert_allclose(spline.build(FOUR).segments, FOUR_NATURAL, atol=1e-15)
    # none, tension 1: segment 1 is (1,1), (1,1) + (1.5, 0.5)/3, (3,1) - (1.5, -0.5)/3, (3,1)
    plain = spline.build(FOUR, bias="none").segments
    np.testing.assert_allclose(plain[1], [[1, 1], [1.5, 7 / 6], [2.5, 7 / 6], [3, 1]], atol=1e-15)
    paper = spline.build(FOUR, ends="paper")
    np.testing.assert_allclose(paper.segments, FOUR_NATURAL[1:2], atol=1e-15)
    assert paper.start.tolist() == [1]


def test_four_points_closed_rectangle() -> None:
    # T_0 = (P1 - P3)/2 = (2, -1), T_1 = (2, 1), T_2 = (-2, 1), T_3 = (-2, -1);
    # every segment solves with x = y = 1, tension 2 doubles the tangents.
    c = spline.build([[0, 0], [4, 0], [4, 2], [0, 2]], closed=True)
    want = [
        [[0, 0], [4 / 3, -2 / 3], [8 / 3, -2 / 3], [4, 0]],
        [[4, 0], [16 / 3, 2 / 3], [16 / 3, 4 / 3], [4, 2]],
        [[4, 2], [8 / 3, 8 / 3], [4 / 3, 8 / 3], [0, 2]],
        [[0, 2], [-4 / 3, 4 / 3], [-4 / 3, 2 / 3], [0, 0]],
    ]
    np.testing.assert_allclose(c.segments, want, atol=1e-15)


@pytest.mark.parametrize("n", [5, 9, 64])
@pytest.mark.parametrize("closed", [False, True])
def test_many_points_segment_count(n: int, closed: bool) -> None:
    th = np.linspace(0, 3, n)
    p = np.c_[th, np.sin(3 * th)]
    assert len(spline.build(p, closed=closed).segments) == (n if closed else n - 1)
    if not closed:
        assert len(spline.build(p, ends="paper").segments) == n - 3


@pytest.mark.parametrize("tangents", HEURISTICS)
@pytest.mark.parametrize("bias", MODES)
def test_circle_radial_error_is_smallest_at_the_default_tension(bias: str, tangents: str) -> None:
    # the specification's default: on 64 points of a circle the radial error is
    # below 1e-5 of the radius, and larger at the default +- 0.05
    r = 3.0
    th = 2 * np.pi * np.arange(64) / 64
    p = r * np.c_[np.cos(th), np.sin(th)]
    s = np.linspace(0, 1, 101)

    def error(t: float | None) -> float:
        q = bernstein(
            spline.build(p, closed=True, bias=bias, tangents=tangents, tension=t).segments, s
        )
        return float(np.abs(np.hypot(q[..., 0], q[..., 1]) - r).max() / r)

    t0 = spline.DEFAULT_TENSION[bias]
    assert error(None) == error(t0)
    assert error(t0) < 1e-5
    assert error(t0) < error(t0 - 0.05) and error(t0) < error(t0 + 0.05)


# --- errors, with their exact messages -------------------------------------------

P3 = [[0, 0], [1, 1], [2, 0]]

ERRORS = [
    (
        dict(points=[[1, 1], [1, 1]]),
        "`points` needs at least 2 distinct points for an open curve, got 1",
    ),
    (
        dict(points=[[0, 0], [1, 0], [0, 0]], closed=True),
        "`points` needs at least 3 distinct points for a closed curve, got 2",
    ),
    (dict(points="abc"), "`points` must be an array of numbers, got 'abc'"),
    (dict(points=[[0, 0], [1]]), "`points` must be an array of numbers, got [[0, 0], [1]]"),
    (dict(points=[[0, 0, 0], [1, 1, 1]]), "`points` must have shape (n, 2), got shape (2, 3)"),
    (dict(points=[1, 2, 3]), "`points` must have shape (n, 2), got shape (3,)"),
    (
        dict(points=[[0, 0], [np.inf, 1]]),
        "`points` must be finite, got inf at point 1",
    ),
    (dict(points=P3, closed=1), "`closed` must be a bool, got 1"),
    (
        dict(points=P3, tangents="cubic"),
        "`tangents` must be one of catmull-rom, centripetal, chordal, bisector, given; got 'cubic'",
    ),
    (dict(points=P3, bias="auto"), "`bias` must be one of natural, none, manual; got 'auto'"),
    (dict(points=P3, ends="clamped"), "`ends` must be one of parabola, paper; got 'clamped'"),
    (dict(points=P3, tension=-1), "`tension` must be >= 0, got -1.0 at point 0"),
    (
        dict(points=P3, tension=[1, -0.5, 1]),
        "`tension` must be >= 0, got -0.5 at point 1",
    ),
    (
        dict(points=P3, tension=[1, 2]),
        "`tension` must be a number or have one value per point (3), got shape (2,)",
    ),
    (dict(points=P3, tension=np.nan), "`tension` must be finite, got nan"),
    (dict(points=P3, tension="x"), "`tension` must be an array of numbers, got 'x'"),
    (
        dict(points=P3, bias="manual", bias_value=1),
        "`bias_value` must be in (-1, 1), got 1.0 at point 0",
    ),
    (
        dict(points=P3, bias="manual", bias_value=[0, -1.5, 0]),
        "`bias_value` must be in (-1, 1), got -1.5 at point 1",
    ),
    (
        dict(points=P3, tangents="given"),
        "`given_tangents` is required with tangents='given', got None",
    ),
    (
        dict(points=P3, given_tangents=[[1, 0]] * 3),
        "`given_tangents` needs tangents='given', got tangents='catmull-rom'",
    ),
    (
        dict(points=P3, tangents="given", given_tangents=[[1, 0]] * 2),
        "`given_tangents` must have shape (3, 2), got shape (2, 2)",
    ),
    (
        dict(points=P3, tangents="given", given_tangents=[[1, 0], [1, np.nan], [0, 1]]),
        "`given_tangents` must be finite, got nan at point 1",
    ),
    (dict(points=P3, ends="paper"), "`ends='paper'` needs at least 4 distinct points, got 3"),
    (
        dict(points=[[0, 0], [1, 1], [2, 0], [2, 0]], ends="paper"),
        "`ends='paper'` needs at least 4 distinct points, got 3",
    ),
]


@pytest.mark.parametrize(("kwargs", "message"), ERRORS)
def test_errors_name_the_argument_and_the_value(kwargs: dict, message: str) -> None:
    with pytest.raises(spline.SplineError) as info:
        spline.build(**kwargs)
    assert str(info.value) == message
    assert isinstance(info.value, ValueError)


def test_tension_zero_is_allowed_and_bias_value_needs_no_manual_mode() -> None:
    assert spline.build(P3, tension=0).segments.shape == (2, 4, 2)
    # bias_value is validated whatever the mode (documented here, not in the spec)
    with pytest.raises(spline.SplineError):
        spline.build(P3, bias_value=2)


# --- points kept and dropped ---------------------------------------------------------


def test_repeated_points_are_dropped_and_reported() -> None:
    c = spline.build([[0, 0], [0, 0], [1, 1], [2, 0], [2, 0], [3, 3]])
    assert c.index.tolist() == [0, 2, 3, 5]
    assert c.dropped == (1, 4)
    np.testing.assert_array_equal(c.points, [[0, 0], [1, 1], [2, 0], [3, 3]])


def test_closing_duplicate_is_dropped() -> None:
    c = spline.build([[0, 0], [2, 0], [0, 2], [0, 0]], closed=True)
    assert c.index.tolist() == [0, 1, 2]
    np.testing.assert_allclose(
        c.segments, spline.build([[0, 0], [2, 0], [0, 2]], closed=True).segments
    )


def test_trailing_dropped_points_are_reported() -> None:
    assert spline.build([[0, 0], [2, 0], [0, 2], [0, 0]], closed=True).dropped == (3,)
    assert spline.build([[0, 0], [1, 1], [1, 1]]).dropped == (2,)


def test_closed_curve_keeps_inner_copies_of_the_first_point() -> None:
    # a figure eight through the origin twice: only a trailing copy may go
    eight = [[0, 0], [1, 1], [2, 0], [1, -1], [0, 0], [-1, 1], [-2, 0], [-1, -1]]
    c = spline.build(eight, closed=True)
    assert c.index.tolist() == list(range(8))
    assert np.isfinite(c.segments).all()


# --- properties -------------------------------------------------------------------------

coord = st.integers(-(10**6), 10**6).map(lambda v: v / 1e4)
generic_points = st.lists(st.tuples(coord, coord), min_size=3, max_size=10).map(np.array)
grid_points = st.lists(
    st.tuples(st.integers(-5, 5), st.integers(-5, 5)), min_size=3, max_size=9
).map(lambda v: np.array(v, dtype=float))


def hairpin(p: np.ndarray, closed: bool) -> bool:
    """Some chord exactly reverses the one before: a zero tangent (up to rounding)."""
    d = np.diff(np.concatenate([p, p[:1]]) if closed else p, axis=0)
    d_in, d_out = (np.roll(d, 1, axis=0), d) if closed else (d[:-1], d[1:])
    cross = d_in[:, 0] * d_out[:, 1] - d_in[:, 1] * d_out[:, 0]
    return bool(((cross == 0) & (np.einsum("ij,ij->i", d_in, d_out) < 0)).any())


def built(p: np.ndarray, **kw: object) -> spline.Curve:
    """``build``, with inputs that drop points assumed away (index-to-index comparisons)."""
    try:
        c = spline.build(p, **kw)  # type: ignore[arg-type]
    except spline.SplineError:
        assume(False)
        raise
    assume(len(c.points) == len(p))  # nothing dropped: comparisons stay index to index
    assert np.isfinite(c.segments).all()
    return c


@settings(max_examples=60, deadline=None)
@given(grid_points, st.booleans(), st.sampled_from(HEURISTICS), st.sampled_from(MODES))
def test_segments_interpolate_the_points(
    p: np.ndarray, closed: bool, tangents: str, bias: str
) -> None:
    c = built(p, closed=closed, tangents=tangents, bias=bias)
    n = len(p)
    ends = [(i, (i + 1) % n) for i in range(n if closed else n - 1)]
    for seg, (i, j) in zip(c.segments, ends, strict=True):
        assert seg[0].tolist() == p[i].tolist() and seg[3].tolist() == p[j].tolist()


@settings(max_examples=60, deadline=None)
@given(generic_points, st.booleans(), st.sampled_from(HEURISTICS), st.sampled_from(MODES))
def test_joins_are_g1(p: np.ndarray, closed: bool, tangents: str, bias: str) -> None:
    # a hairpin has a zero tangent: a cusp, not a G1 join
    assume(not hairpin(p, closed))
    c = built(p, closed=closed, tangents=tangents, bias=bias)
    seg = c.segments
    arriving = seg[:, 3] - seg[:, 2]
    leaving = seg[:, 1] - seg[:, 0]
    a, b = (arriving, np.roll(leaving, -1, axis=0)) if closed else (arriving[:-1], leaving[1:])
    na, nb = np.hypot(*a.T), np.hypot(*b.T)
    assert (na > 0).all() and (nb > 0).all()
    # a handle is the difference of two stored control points, each rounded to within
    # eps of its size: its direction is known to ~2 eps |p| / |handle| (a tiny handle
    # next to a far point knows its direction less well than 1e-9)
    rounding = 4 * np.finfo(float).eps * np.abs(seg).max() / np.minimum(na, nb)
    gap = np.abs(a / na[:, None] - b / nb[:, None]).max(axis=1)
    assert (gap <= 1e-9 + rounding).all(), (gap, rounding)


def similarity(p: np.ndarray, angle: float, scale: float, shift: tuple, mirror: bool) -> np.ndarray:
    rot = scale * np.array(
        [[math.cos(angle), -math.sin(angle)], [math.sin(angle), math.cos(angle)]]
    )
    if mirror:
        rot = rot @ np.diag([1.0, -1.0])
    return p @ rot.T + np.array(shift)


@settings(max_examples=60, deadline=None)
@given(
    grid_points,
    st.booleans(),
    st.sampled_from(HEURISTICS),
    st.sampled_from(MODES),
    st.floats(-math.pi, math.pi),
    st.floats(0.01, 100.0),
    st.tuples(st.floats(-100, 100), st.floats(-100, 100)),
    st.booleans(),
)
def test_similarity_commutes_with_build(
    p: np.ndarray,
    closed: bool,
    tangents: str,
    bias: str,
    angle: float,
    scale: float,
    shift: tuple,
    mirror: bool,
) -> None:
    c = built(p, closed=closed, tangents=tangents, bias=bias)
    moved = built(
        similarity(p, angle, scale, shift, mirror), closed=closed, tangents=tangents, bias=bias
    )
    want = similarity(c.segments.reshape(-1, 2), angle, scale, shift, mirror).reshape(-1, 4, 2)
    size = scale * (np.abs(c.segments).max() + 1) + np.abs(shift).max()
    np.testing.assert_allclose(moved.segments, want, atol=1e-9 * size)


@settings(max_examples=60, deadline=None)
@given(grid_points, st.booleans(), st.sampled_from(HEURISTICS), st.sampled_from(MODES))
def test_reversed_points_give_the_reversed_curve(
    p: np.ndarray, closed: bool, tangents: str, bias: str
) -> None:
    c = built(p, closed=closed, tangents=tangents, bias=bias)
    r = built(p[::-1].copy(), closed=closed, tangents=tangents, bias=bias)
    n = len(p)
    order = [(n - 2 - i) % n for i in range(n)] if closed else list(range(n - 2, -1, -1))
    want = c.segments[order][:, ::-1]
    np.testing.assert_allclose(r.segments, want, atol=1e-9 * (np.abs(want).max() + 1))
    # case ii and iii swap, case i and degenerate stay (same-direction parallel
    # tangents aside: they are labelled ii both ways)
    swap = np.array([0, 1, 3, 2])
    e = c.directions[order]
    keep = np.abs(e[:, 0, 0] * e[:, 1, 1] - e[:, 0, 1] * e[:, 1, 0]) > 1e-9
    assert (r.case[keep] == swap[c.case[order]][keep]).all()


@settings(max_examples=60, deadline=None)
@given(grid_points, st.integers(1, 8), st.sampled_from(HEURISTICS), st.sampled_from(MODES))
def test_closed_curve_wraps_around(p: np.ndarray, shift: int, tangents: str, bias: str) -> None:
    c = built(p, closed=True, tangents=tangents, bias=bias)
    r = built(np.roll(p, -shift, axis=0), closed=True, tangents=tangents, bias=bias)
    want = np.roll(c.segments, -shift, axis=0)
    np.testing.assert_allclose(r.segments, want, atol=1e-12 * (np.abs(want).max() + 1))


@settings(max_examples=40, deadline=None)
@given(generic_points, st.booleans(), st.sampled_from(HEURISTICS), st.sampled_from(MODES))
def test_tension_zero_gives_the_control_polygon(
    p: np.ndarray, closed: bool, tangents: str, bias: str
) -> None:
    c = built(p, closed=closed, tangents=tangents, bias=bias, tension=0)
    q = np.concatenate([p, p[:1]]) if closed else p
    want = np.stack([q[:-1], q[:-1], q[1:], q[1:]], axis=1)
    np.testing.assert_array_equal(c.segments, want)


@settings(max_examples=60, deadline=None)
@given(
    generic_points,
    st.booleans(),
    st.sampled_from(HEURISTICS),
    st.sampled_from(MODES),
    st.data(),
    st.floats(0.0, 5.0),
)
def test_per_point_tension_scales_only_its_point(
    p: np.ndarray, closed: bool, tangents: str, bias: str, data: st.DataObject, t_new: float
) -> None:
    n = len(p)
    j = data.draw(st.integers(0, n - 1))
    base = 1.5
    t = np.full(n, base)
    t[j] = t_new
    c = built(p, closed=closed, tangents=tangents, bias=bias, tension=base)
    d = built(p, closed=closed, tangents=tangents, bias=bias, tension=t)
    want = c.segments.copy()
    k = len(want)
    # the handles at point j: c1 of the segment leaving j, c2 of the one arriving
    if closed or j < n - 1:
        want[j % k, 1] = p[j] + (want[j % k, 1] - p[j]) * (t_new / base)
    if closed or j > 0:
        want[(j - 1) % k, 2] = p[j] + (want[(j - 1) % k, 2] - p[j]) * (t_new / base)
    np.testing.assert_allclose(d.segments, want, atol=1e-12 * (np.abs(want).max() + 1))


def test_per_segment_bias() -> None:
    # (0,0), (3,0), (3,4) open, manual, tension 1, b = (0.5, -0.25, 0):
    # segment 0: |m0| = 1.5 * 3 = 4.5, |m1| = 0.5 * 3 = 1.5; segment 1: |m0| = 0.75 * 4 = 3,
    # |m1| = 1.25 * 4 = 5.  Directions (catmull-rom, parabola ends): T_1 = (1.5, 2) -> (0.6, 0.8),
    # m_0 = 2(3, 0) - T_1 = (4.5, -2), m_2 = 2(0, 4) - T_1 = (-1.5, 6).
    c = spline.build([[0, 0], [3, 0], [3, 4]], bias="manual", bias_value=[0.5, -0.25, 0])
    e0 = np.array([4.5, -2]) / math.hypot(4.5, -2)
    e2 = np.array([-1.5, 6]) / math.hypot(-1.5, 6)
    e1 = np.array([0.6, 0.8])
    want = [
        [[0, 0], 4.5 * e0 / 3, [3, 0] - 1.5 * e1 / 3, [3, 0]],
        [[3, 0], [3, 0] + 3 * e1 / 3, [3, 4] - 5 * e2 / 3, [3, 4]],
    ]
    np.testing.assert_allclose(c.segments, want, atol=1e-14)
    # a global b = 0.5 is the same as b = 0.5 at every point
    np.testing.assert_allclose(
        spline.build([[0, 0], [3, 0], [3, 4]], bias="manual", bias_value=0.5).segments,
        spline.build([[0, 0], [3, 0], [3, 4]], bias="manual", bias_value=[0.5] * 3).segments,
    )


def test_default_tension_per_mode() -> None:
    assert spline.DEFAULT_TENSION == {"natural": 2.0, "none": 1.0, "manual": 1.0}
    for bias, t in spline.DEFAULT_TENSION.items():
        a = spline.build(FOUR, bias=bias).segments
        np.testing.assert_array_equal(a, spline.build(FOUR, bias=bias, tension=t).segments)
        assert spline.build(FOUR, bias=bias).tension.tolist() == [t] * 4
