"""spline.overlay: the overlays' geometry against the paper's construction and dense numerics.

Expected values come from ``paper_reference`` (Catmull-Rom tangents, the natural
bias and its mirrored solve, written from the specification), from Bernstein
derivatives written here, from the geometry report, and from hand computation.
"""

from __future__ import annotations

import math

import numpy as np
import paper_reference as R
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from spline import SplineError, build, overlay
from spline.report import report

COORD = st.integers(-40, 40)
POINTS = st.lists(st.tuples(COORD, COORD), min_size=3, max_size=8, unique=True)


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]


def _unit(v: np.ndarray) -> np.ndarray:
    return v / np.hypot(v[..., 0], v[..., 1])[..., None]


def _bernstein(seg: np.ndarray, s: np.ndarray) -> tuple[np.ndarray, ...]:
    """Point, first and second derivatives ``(k, m, 2)`` of cubic Beziers, from the hull."""
    p0, c1, c2, p1 = (seg[:, None, j] for j in range(4))
    u, s = 1.0 - s[None, :, None], s[None, :, None]
    b = u**3 * p0 + 3 * u * u * s * c1 + 3 * u * s * s * c2 + s**3 * p1
    d1 = 3 * (u * u * (c1 - p0) + 2 * u * s * (c2 - c1) + s * s * (p1 - c2))
    d2 = 6 * (u * (c2 - 2 * c1 + p0) + s * (p1 - 2 * c2 + c1))
    return b, d1, d2


def _reference(points: list[tuple[int, int]], closed: bool) -> tuple[list, list, list]:
    p = R.fractions(points)
    segments, records = R.natural_segments(p, closed)
    return p, R.catmull_rom_tangents(p, closed), records


def _distinct(points: list[tuple[int, int]]) -> bool:
    return all(points[i] != points[i - 1] for i in range(1, len(points)))


@settings(max_examples=100, deadline=None)
@given(POINTS, st.booleans())
def test_apex_lies_on_both_tangent_lines(points: list[tuple[int, int]], closed: bool) -> None:
    curve = build(points, closed=closed)
    p, m, records = _reference(points, closed)
    tri = overlay.apex_triangles(curve)
    case_i = [j for j, r in enumerate(records) if r.case == R.CASE_I]
    assert len(tri) == len(case_i)
    n = len(p)
    for (a, apex, b), j in zip(tri, case_i, strict=True):
        p0, p1 = np.array(p[j], float), np.array(p[(j + 1) % n], float)
        t0, t1 = np.array(m[j], float), np.array(m[(j + 1) % n], float)
        assert np.array_equal(a, p0) and np.array_equal(b, p1)
        size = np.hypot(*(p1 - p0)) + np.hypot(*(apex - p0))
        # on p0 + x T0 with x > 0 and on p1 - y T1 with y > 0
        assert abs(_cross(_unit(t0), apex - p0)) <= 1e-9 * size
        assert abs(_cross(_unit(t1), apex - p1)) <= 1e-9 * size
        assert np.dot(apex - p0, t0) > 0 and np.dot(p1 - apex, t1) > 0


def test_apex_of_a_hand_computed_segment() -> None:
    # the first segment of (0,0), (1,1), (2,0): T0 = 2 (1,1) - (1,0) = (1,2), T1 = (1,0);
    # x T0 + y T1 = (1,1) gives x = 1/2, y = 1/2, the apex (1/2, 1)
    assert overlay.apex_triangles(build([[0, 0], [1, 1], [2, 0]]))[0].tolist() == [
        [0.0, 0.0],
        [0.5, 1.0],
        [1.0, 1.0],
    ]


@settings(max_examples=100, deadline=None)
@given(POINTS, st.booleans())
def test_reflections_mirror_t0_and_cross_the_chord(
    points: list[tuple[int, int]], closed: bool
) -> None:
    curve = build(points, closed=closed)
    p, m, records = _reference(points, closed)
    found = overlay.reflections(curve)
    want = [j for j, r in enumerate(records) if r.case in (R.CASE_II, R.CASE_III)]
    assert found.segment.tolist() == want
    n = len(p)
    for row, j in enumerate(want):
        d = R.sub(p[(j + 1) % n], p[j])
        mirrored = np.array(R.mirror(m[j], d), float)
        p0 = np.array(p[j], float)
        start, end = found.line[row]
        assert np.array_equal(start, p0)
        v = end - p0
        h = math.hypot(float(d[0]), float(d[1]))
        assert abs(_cross(_unit(mirrored), v)) <= 1e-9 * (h + np.hypot(*v))
        assert np.dot(v, mirrored) > 0
        # the segment crosses its chord once inside: the dense samples change side there
        seg = curve.segments[j : j + 1]
        s = np.linspace(0.0, 1.0, 20001)[1:-1]
        b = _bernstein(seg, s)[0][0]
        u = np.array(d, float) / h
        side = _cross(u, b - p0)
        tiny = 1e-12 * h
        sign = np.where(np.abs(side) <= tiny, 0, np.sign(side))
        changes = np.flatnonzero((sign[1:] * sign[:-1] < 0) | (sign[1:] == 0))
        crossing = found.crossing[row]
        if len(changes) == 0:
            assert np.isnan(crossing).all()
            continue
        assert len(changes) == 1
        lo, hi = s[changes[0]], s[changes[0] + 1]
        for _ in range(60):  # bisection on the side of the chord
            mid = 0.5 * (lo + hi)
            f = _cross(u, _bernstein(seg, np.array([lo, mid]))[0][0] - p0)
            lo, hi = (lo, mid) if f[0] * f[1] <= 0 else (mid, hi)
        assert np.hypot(*(crossing - _bernstein(seg, np.array([lo]))[0][0, 0])) <= 1e-9 * h


def test_reflection_of_a_hand_computed_s() -> None:
    # (0,0), (1,0), (2,1), (3,1): the middle segment is an S symmetric about (1.5, 0.5)
    found = overlay.reflections(build([[0, 0], [1, 0], [2, 1], [3, 1]]))
    assert found.segment.tolist() == [1]
    assert np.allclose(found.crossing, [[1.5, 0.5]], atol=1e-12)


@settings(max_examples=60, deadline=None)
@given(POINTS, st.booleans())
def test_comb_teeth_are_normal_and_proportional_to_curvature(
    points: list[tuple[int, int]], closed: bool
) -> None:
    curve = build(points, closed=closed)
    extent = 80.0
    comb = overlay.comb(curve, extent)
    s = np.linspace(0.0, 1.0, overlay.COMB_SAMPLES)
    b, d1, d2 = _bernstein(curve.segments, s)
    assert np.allclose(comb.base, b, rtol=0, atol=1e-9 * extent)
    tooth = comb.tip - comb.base
    speed = np.hypot(d1[..., 0], d1[..., 1])
    k = _cross(d1, d2) / np.maximum(speed, 1e-300) ** 3
    k = np.where(np.abs(k) * extent < 1e-9, 0.0, k)  # collinear points: rounding noise
    ok = speed > 1e-6 * extent
    length = np.hypot(tooth[..., 0], tooth[..., 1])
    assert np.all(np.abs(np.einsum("kmi,kmi->km", tooth, d1)) <= 1e-9 * extent * speed + 1e-12)
    top = np.abs(k[ok]).max()
    if top == 0:
        assert comb.scale == 0 and np.all(length == 0)
        return
    assert length.max() == pytest.approx(extent / 10, rel=1e-9)
    assert np.allclose(length[ok], np.abs(k[ok]) * extent / 10 / top, rtol=1e-6, atol=1e-9)
    # teeth point away from the centre of curvature: against the left normal where k > 0
    left = np.stack([-d1[..., 1], d1[..., 0]], -1)
    side = np.einsum("kmi,kmi->km", tooth, left)
    assert np.all(side[ok & (k > 1e-9)] < 0) and np.all(side[ok & (k < -1e-9)] > 0)


def test_comb_of_a_straight_curve_is_flat() -> None:
    comb = overlay.comb(build([[0, 0], [1, 0], [2, 0]]), 2.0)
    assert comb.scale == 0.0 and np.array_equal(comb.tip, comb.base)


@settings(max_examples=100, deadline=None)
@given(POINTS, st.booleans())
def test_handles_end_at_the_control_points(points: list[tuple[int, int]], closed: bool) -> None:
    curve = build(points, closed=closed)
    want = np.array(R.as_floats(R.natural_segments(R.fractions(points), closed)[0]))
    lines, controls = overlay.handles(curve)
    assert np.allclose(lines[0::2], want[:, :2], atol=1e-9)
    assert np.allclose(lines[1::2], want[:, 2:], atol=1e-9)
    assert np.allclose(controls.reshape(-1, 2, 2), want[:, 1:3], atol=1e-9)


@settings(max_examples=100, deadline=None)
@given(POINTS, st.booleans())
def test_tangent_lines_are_centred_on_the_points(
    points: list[tuple[int, int]], closed: bool
) -> None:
    curve = build(points, closed=closed)
    p, m, _ = _reference(points, closed)
    lines = overlay.tangent_lines(curve, 50.0)
    assert len(lines) == len(p)
    for (a, b), q, t in zip(lines, p, m, strict=True):
        assert np.allclose((a + b) / 2, np.array(q, float), atol=1e-12)
        assert np.hypot(*(b - a)) == pytest.approx(2 * 50.0 / 25, rel=1e-12)
        assert abs(_cross(_unit(np.array(t, float)), b - a)) <= 1e-9
        assert np.dot(b - a, np.array(t, float)) > 0


def test_polygon_open_and_closed() -> None:
    pts = [[0, 0], [2, 0], [1, 1]]
    assert overlay.polygon(build(pts)).tolist() == [[0, 0], [2, 0], [1, 1]]
    assert overlay.polygon(build(pts, closed=True)).tolist() == [[0, 0], [2, 0], [1, 1], [0, 0]]


@pytest.mark.parametrize(
    "points, closed",
    [
        ([[0, 0], [1, 1], [2, 0], [1, -1], [0, 0.2], [-1, 1], [-2, 0], [-1, -1]], True),
        ([[0, 0], [1, 0], [2, 1], [3, 1], [4, 0], [5, 0]], False),
        ([[0, 0], [2, 2], [2, 0], [0, 2]], False),
    ],
)
def test_marked_points_are_the_reports(points: list[list[float]], closed: bool) -> None:
    curve = build(points, closed=closed)
    bends, crossings = overlay.marked_points(curve)
    r = report(curve)
    assert bends.tolist() == [list(q["point"]) for q in r.inflections]
    assert crossings.tolist() == [list(q) for q in r.self_intersections]


def test_marked_points_of_a_figure_eight_cross_at_its_centre() -> None:
    # by symmetry the lobes of this eight cross at the origin, once
    eight = [[0, 0], [1, 1], [2, 0], [1, -1], [0, 0], [-1, 1], [-2, 0], [-1, -1]]
    _, crossings = overlay.marked_points(build(eight, closed=True))
    assert len(crossings) == 1 and np.allclose(crossings, 0.0, atol=1e-9)


def test_sizes_and_legend_layout() -> None:
    assert overlay.sizes(600.0)["point"] == 3.0 and overlay.sizes(600.0)["comb"] == 60.0
    g = overlay.legend_rows([0.0, -10.0, 30.0, 0.0], 3, 10, 30.0)  # text size 1
    assert g.anchors.tolist() == [[3.5, 1.5], [3.5, 3.0], [3.5, 4.5]]
    assert g.keys[0].tolist() == [[0.0, 1.15], [3.0, 1.15]]
    assert g.bbox == (0.0, 0.0, 9.5, 5.0) and g.size == 1.0


@pytest.mark.parametrize("bad", [0.0, -1.0, math.inf, math.nan])
def test_sizes_refuse_bad_extents(bad: float) -> None:
    with pytest.raises(SplineError, match="`size` must be a finite number > 0"):
        overlay.sizes(bad)


def test_bad_arguments_name_the_parameter() -> None:
    with pytest.raises(SplineError, match="`samples` must be an int >= 2, got 1"):
        overlay.comb(build([[0, 0], [1, 1], [2, 0]]), 1.0, samples=1)
    with pytest.raises(SplineError, match="`curve` must be a spline.Curve, got list"):
        overlay.polygon([[0, 0]])  # type: ignore[arg-type]
