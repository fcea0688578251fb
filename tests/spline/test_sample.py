"""Polylines: uniform samples, equal arc-length spacing, adaptive flattening."""

import numpy as np
import pytest
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st

import spline
from spline import length as L
from spline import sample as S


def casteljau(seg, s):
    """Points ``(m, 2)`` of one segment ``(4, 2)`` by repeated linear interpolation."""
    s = np.asarray(s, dtype=float)[:, None, None]
    p = np.broadcast_to(np.asarray(seg, dtype=float), (len(s), 4, 2))
    for _ in range(3):
        p = (1 - s) * p[:, :-1] + s * p[:, 1:]
    return p[:, 0]


def on_curve(segments, line):
    """The exact curve points at the polyline's recorded ``(segment, s)``."""
    out = np.empty_like(line.points)
    for i in np.unique(line.segment):
        at = line.segment == i
        out[at] = casteljau(segments[i], line.s[at])
    return out


def wiggle(n, closed):
    t = np.linspace(0, 2 * np.pi, n, endpoint=not closed)
    return np.c_[3 * np.cos(t) * (1 + 0.3 * np.sin(3 * t)), 2 * np.sin(t) + 0.1 * t]


coord = st.floats(-10, 10, allow_nan=False, allow_infinity=False)


def chain(points):
    """Joined segments from ``3k + 1`` points: segment ``i`` is points ``3i .. 3i + 3``."""
    p = np.array(points, dtype=float)
    k = (len(p) - 1) // 3
    return np.stack([p[3 * i : 3 * i + 4] for i in range(k)])


segments = st.lists(st.tuples(coord, coord), min_size=4, max_size=13).map(chain)

LADDER = [(2, False), (3, False), (4, False), (50, False), (3, True), (4, True), (50, True)]


# --------------------------------------------------------------- per_segment


@pytest.mark.parametrize("n_points, closed", LADDER)
@pytest.mark.parametrize("n", [1, 3, 16])
def test_per_segment_ladder(n_points, closed, n):
    pts = [[0, 0], [1, 1]] if n_points == 2 else wiggle(n_points, closed)
    c = spline.build(pts, closed=closed)
    k = len(c.segments)
    assert k == (n_points if closed else n_points - 1)
    line = S.per_segment(c.segments, n)
    assert line.points.shape == (k * n + 1, 2)
    assert line.segment.dtype == np.intp and line.s.dtype == np.float64
    assert line.segment.tolist() == [i for i in range(k) for _ in range(n)] + [k - 1]
    np.testing.assert_array_equal(line.s, np.r_[np.tile(np.arange(n) / n, k), 1.0])
    assert line.points[0].tolist() == c.points[0].tolist()
    end = c.points[0] if closed else c.points[-1]
    assert line.points[-1].tolist() == end.tolist()
    # every segment's first sample is exactly its start point
    np.testing.assert_array_equal(line.points[:-1:n], c.segments[:, 0])
    np.testing.assert_allclose(line.points, on_curve(c.segments, line), atol=1e-12)


@settings(max_examples=100, deadline=None)
@given(segments, st.integers(1, 20))
def test_per_segment_points_lie_on_the_curve(seg, n):
    line = S.per_segment(seg, n)
    assert len(line.points) == len(seg) * n + 1
    np.testing.assert_allclose(line.points, on_curve(seg, line), atol=1e-11)


def test_per_segment_accepts_numpy_integers():
    seg = [[[0, 0], [1, 0], [2, 0], [3, 0]]]
    assert S.per_segment(seg, np.int64(3)).points[:, 0].tolist() == [0.0, 1.0, 2.0, 3.0]


# ---------------------------------------------------------------- by_spacing


def polyline_arc(seg, index, s, per=4000):
    """Arc length from the start to each ``(index, s)`` along a fine exact-point polyline."""
    grid = np.linspace(0, 1, per + 1)
    fine = [casteljau(x, grid) for x in seg]
    seglen = np.array([np.hypot(*np.diff(f, axis=0).T).sum() for f in fine])
    before = np.r_[0, np.cumsum(seglen)]
    out = []
    for i, si in zip(index, s, strict=True):
        j = min(int(si * per), per - 1)
        f = fine[i]
        inside = np.hypot(*np.diff(f[: j + 1], axis=0).T).sum()
        tail = np.hypot(*(casteljau(seg[i], [si])[0] - f[j]))
        out.append(before[i] + inside + tail)
    return np.array(out)


@pytest.mark.parametrize("closed", [False, True])
def test_by_spacing_is_equal_arc_length(closed):
    c = spline.build(wiggle(7, closed), closed=closed)
    seg = c.segments
    total = L.length(seg)
    d = total / 23.4
    line = S.by_spacing(seg, d)
    assert len(line.points) == 25  # 0, D, ..., 23 D and the end
    arc = polyline_arc(seg, line.segment, line.s)
    gaps = np.diff(arc)
    np.testing.assert_allclose(gaps[:-1], d, rtol=1e-6)
    assert gaps[-1] == pytest.approx(0.4 * d, rel=1e-5)
    # the inverse agrees with the recorded parameters
    index, s = L.parameter_at_length(seg, d * np.arange(24))
    np.testing.assert_array_equal(index, line.segment[:-1])
    np.testing.assert_allclose(s, line.s[:-1], atol=1e-12)
    np.testing.assert_allclose(line.points, on_curve(seg, line), atol=1e-12)
    end = c.points[0] if closed else c.points[-1]
    assert line.points[-1].tolist() == end.tolist()
    assert (line.segment[-1], line.s[-1]) == (len(seg) - 1, 1.0)


def test_by_spacing_remainder_rules():
    seg = [[[0, 0], [1, 0], [2, 0], [3, 0]]]
    # an exact multiple: no near-duplicate last point
    assert S.by_spacing(seg, 1.0).points[:, 0].round(12).tolist() == [0, 1, 2, 3]
    # spacing longer than the curve: start and end
    assert S.by_spacing(seg, 10.0).points[:, 0].tolist() == [0.0, 3.0]
    # a tiny remainder is absorbed by the last interval
    x = S.by_spacing(seg, 1.0 - 1e-12).points[:, 0]
    assert len(x) == 4 and x[-1] == 3.0


def left_part(seg, s):
    """Control points of ``seg`` on [0, s]: the first points of de Casteljau's levels."""
    p = np.asarray(seg, dtype=float)
    left = [p[0]]
    for _ in range(3):
        p = (1 - s) * p[:-1] + s * p[1:]
        left.append(p[0])
    return np.array(left)


@settings(max_examples=40, deadline=None)
@given(segments, st.floats(0.02, 0.5))
def test_by_spacing_gaps_by_subdivision(seg, frac):
    # arc length to each point = whole segments before it + the split-off left part
    total = L.length(seg)
    if total < 1e-6:
        return
    line = S.by_spacing(seg, frac * total)
    parts = [L.length([left_part(seg[i], s)]) for i, s in zip(line.segment, line.s, strict=True)]
    arc = L.cumulative(seg)[line.segment] + np.array(parts)
    gaps = np.diff(arc)
    np.testing.assert_allclose(gaps[:-1], frac * total, rtol=1e-8, atol=1e-9 * total)
    assert 0 < gaps[-1] <= frac * total * (1 + 1e-8)


# ------------------------------------------------------------------- flatten


def chord_distances(seg, line, per=33):
    """Max over fine samples of each piece's curve of the distance to that piece's chord."""
    a, b = line.points[:-1], line.points[1:]
    i = line.segment[:-1]
    s0 = line.s[:-1]
    s1 = np.where(line.segment[1:] == i, line.s[1:], 1.0)
    u = np.linspace(0, 1, per)
    worst = 0.0
    for j in np.unique(i):
        at = i == j
        s = (s0[at, None] + (s1 - s0)[at, None] * u).ravel()
        p = casteljau(seg[j], s).reshape(-1, per, 2)
        ab = (b - a)[at, None]
        t = np.clip(((p - a[at, None]) * ab).sum(-1) / np.maximum((ab * ab).sum(-1), 1e-300), 0, 1)
        gap = p - (a[at, None] + t[..., None] * ab)
        worst = max(worst, float(np.hypot(gap[..., 0], gap[..., 1]).max()))
    return worst


@settings(max_examples=100, deadline=None)
@given(segments, st.floats(-4, -0.5))
def test_flatten_stays_within_tolerance(seg, exponent):
    tol = 10.0**exponent
    line = S.flatten(seg, tol)
    assert chord_distances(seg, line) <= tol * (1 + 1e-9) + 1e-12
    np.testing.assert_allclose(line.points, on_curve(seg, line), atol=1e-11)
    assert (line.segment[-1], line.s[-1]) == (len(seg) - 1, 1.0)


def test_flatten_hausdorff_with_shapely():
    c = spline.build(wiggle(9, True), closed=True, tension=4)
    tol = 1e-3
    line = S.flatten(c.segments, tol)
    fine = S.per_segment(c.segments, 3000).points
    dist = shapely.LineString(fine).hausdorff_distance(shapely.LineString(line.points))
    assert dist <= tol
    assert dist > tol / 20  # the bound is not absurdly loose
    assert line.points[-1].tolist() == line.points[0].tolist()


def test_flatten_count_grows_like_inverse_sqrt_tolerance():
    seg = spline.build(wiggle(10, False)).segments
    n4 = len(S.flatten(seg, 1e-4).points)
    n6 = len(S.flatten(seg, 1e-6).points)
    assert 5 <= n6 / n4 <= 20


def test_flatten_of_a_uniform_line_is_its_end_points():
    line = S.flatten([[[0, 0], [1, 1], [2, 2], [3, 3]]], 1e-9)
    assert line.points.tolist() == [[0, 0], [3, 3]]
    assert line.segment.tolist() == [0, 0] and line.s.tolist() == [0.0, 1.0]


def test_flatten_pieces_by_hand():
    # |B''| = 6 |(0, -1)| at both ends; m = ceil(sqrt(6 / (8 tol)))
    seg = np.array([[[0, 0], [1, 1], [2, 1], [3, 0]]], dtype=float)
    for tol, m in [(1.0, 1), (0.01, 9), (1e-4, 87)]:
        assert len(S.flatten(seg, tol).points) == m + 1


# ---------------------------------------------------------------- validation

LINE = [[[0, 0], [1, 0], [2, 0], [3, 0]]]


@pytest.mark.parametrize("n", [0, -2, 1.5, 2.0, True, "3", None])
def test_bad_n(n):
    with pytest.raises(spline.SplineError, match="`n`"):
        S.per_segment(LINE, n)


@pytest.mark.parametrize("value", [0, -1.0, np.nan, np.inf, "1", True, None])
def test_bad_spacing_and_tolerance(value):
    with pytest.raises(spline.SplineError, match="`spacing`"):
        S.by_spacing(LINE, value)
    with pytest.raises(spline.SplineError, match="`tolerance`"):
        S.flatten(LINE, value)


def test_absurd_requests_are_refused():
    with pytest.raises(spline.SplineError, match="limit"):
        S.flatten(LINE + [[[3, 0], [5, 5], [-5, 5], [0, 0]]], 1e-30)
    with pytest.raises(spline.SplineError, match="limit"):
        S.per_segment(LINE, 10**9)
    with pytest.raises(spline.SplineError, match="limit"):
        S.by_spacing(LINE, 1e-8)
    with pytest.raises(spline.SplineError, match="limit"):
        S.by_spacing(LINE, 5e-324)


def test_segments_must_join_up():
    with pytest.raises(spline.SplineError, match="join up") as err:
        S.per_segment(LINE + [[[3, 1], [4, 0], [5, 0], [6, 0]]], 2)
    assert "after segment 0" in str(err.value)
    # rounding-level gaps are accepted; the next segment's start is used
    near = LINE + [[[3 + 1e-15, 0], [4, 0], [5, 0], [6, 0]]]
    assert S.flatten(near, 0.1).points.tolist() == [[0, 0], [3 + 1e-15, 0], [6, 0]]


def test_bad_segments_are_refused():
    with pytest.raises(spline.SplineError, match="`segments`"):
        S.per_segment([[0, 0], [1, 1]], 4)
    with pytest.raises(spline.SplineError, match="`segments`"):
        S.flatten([[[0, 0], [1, np.inf], [2, 0], [3, 0]]], 0.1)


def test_a_set_sampled_at_once_is_each_curve_sampled_alone():
    from spline import build_set
    from spline.sample import per_segment, per_segment_set

    rng = np.random.default_rng(3)
    # many curves of each size (sampled together, a size at a time), and some longer than
    # a product's block of rows (sampled alone), in between
    sizes = [*rng.integers(2, 30, 300).tolist(), 1500, 3000, *rng.integers(2, 5, 100).tolist()]
    built = build_set(
        [rng.normal(size=(int(n), 2)).cumsum(axis=0) * 10.0 ** rng.uniform(-3, 3) for n in sizes]
    )
    lines = per_segment_set(built.segments, built.offsets, 7)
    for line, c in zip(lines, built.curves, strict=True):
        alone = per_segment(c.segments, 7)
        assert np.array_equal(line.points, alone.points)  # bit for bit
        assert (
            line.segment.tolist() == alone.segment.tolist() and line.s.tolist() == alone.s.tolist()
        )
    # a set that is not joined within a curve is sampled curve by curve: the same refusal
    broken = built.segments.copy()
    broken[1, 0] += 1.0
    with pytest.raises(spline.SplineError):
        per_segment_set(broken, built.offsets, 7)
