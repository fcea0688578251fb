"""Area, bounding box and containment, against hand values, sampling and shapely."""

import numpy as np
import pytest
import shapely
from hypothesis import assume, given, settings
from hypothesis import strategies as st

import spline
from spline.region import bbox, contains_polygon, extent, signed_area
from spline.sample import flatten


def shoelace(p):
    x, y = p[:, 0], p[:, 1]
    return 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))


def dense_box(segments, n=20_001):
    s = np.linspace(0, 1, n)[:, None, None]
    u = 1 - s
    p0, c1, c2, p1 = (segments[None, :, j] for j in range(4))
    pts = (u**3 * p0 + 3 * u * u * s * c1 + 3 * u * s * s * c2 + s**3 * p1).reshape(-1, 2)
    return np.concatenate([pts.min(axis=0), pts.max(axis=0)])


def ring(n, phase=0.0):
    theta = phase + 2 * np.pi * np.arange(n) / n
    return np.c_[np.cos(theta), np.sin(theta)]


def rotate(segments, angle):
    c, s = np.cos(angle), np.sin(angle)
    return segments @ np.array([[c, s], [-s, c]])


def test_tension_zero_area_is_the_shoelace_area():
    dart = np.array([[0, 0], [2, 0], [2, 2], [1, 0.5], [0, 2]], dtype=float)
    c = spline.build(dart, closed=True, tension=0.0)
    # the square 2 x 2 less the notch, base 2 and height 3/2
    assert signed_area(c.segments) == pytest.approx(2.5, abs=1e-15)
    assert signed_area(c.segments[::-1, ::-1]) == pytest.approx(-2.5, abs=1e-15)


@settings(max_examples=60, deadline=None)
@given(st.lists(st.tuples(st.floats(-100, 100), st.floats(-100, 100)), min_size=3, max_size=9))
def test_tension_zero_area_is_the_shoelace_area_of_any_polygon(points):
    pts = np.array(points)
    assume(distinct(pts))
    c = spline.build(pts, closed=True, tension=0.0)
    assert signed_area(c.segments) == pytest.approx(shoelace(c.points), abs=1e-10)


def test_parabola_lune_area():
    # four parabolas over the diamond's sides, apex at the square's corners:
    # each adds 2/3 of its triangle (1/2): 2 + 4/3
    c = spline.build([[1, 0], [0, 1], [-1, 0], [0, -1]], closed=True)
    assert c.quadratic.all()
    assert signed_area(c.segments) == pytest.approx(10 / 3, rel=1e-15)


@pytest.mark.parametrize("n", [4, 12, 100])
def test_area_against_shapely_on_a_fine_flattening(n):
    pts = ring(n) * (1 + 0.3 * np.cos(3 * 2 * np.pi * np.arange(n) / n))[:, None]
    c = spline.build(pts, closed=True)
    tol = 1e-8
    reference = shapely.Polygon(flatten(c.segments, tol).points).area
    # the flattening's chords cut at most tol times the length off the area
    assert abs(signed_area(c.segments) - reference) <= 4 * tol * 10


def test_area_of_a_circle_approximation():
    c = spline.build(ring(64), closed=True)
    assert signed_area(c.segments) == pytest.approx(np.pi, rel=1e-5)


def test_bbox_hand_values():
    seg = np.array([[[0, 0], [0, 1], [1, 1], [1, 0]]], dtype=float)  # top at y = 3/4
    assert bbox(seg).tolist() == [0.0, 0.0, 1.0, 0.75]
    # a circle's points at tension 2: parabolas through the apexes stay inside the unit
    # square and touch it at the four points
    c = spline.build(ring(4), closed=True)
    np.testing.assert_allclose(bbox(c.segments), [-1, -1, 1, 1], atol=1e-15)
    assert extent(c.segments) == pytest.approx(2 * np.sqrt(2))


def test_bbox_where_one_coordinate_has_no_extreme():
    # segment 0 overshoots to x = -3/16 while its y runs monotone
    c = spline.build([[0, 1], [0, 0], [1, 0]], tension=3.0)
    np.testing.assert_allclose(bbox(c.segments[:1]), [-0.1875, 0, 0, 1], atol=1e-15)


def test_bbox_includes_overshoot():
    c = spline.build([[0, 0], [1, 1], [2, 0]], tension=4.0)
    box = bbox(c.segments)
    assert box[3] > 1.0  # the curve overshoots the middle point
    np.testing.assert_allclose(box, dense_box(c.segments), atol=1e-8)


points_strategy = st.lists(
    st.tuples(st.floats(-100, 100), st.floats(-100, 100)), min_size=3, max_size=8
)


def distinct(pts):
    gaps = np.hypot(*np.diff(np.concatenate([pts, pts[:1]]), axis=0).T)
    return gaps.min() > 1e-3


@settings(max_examples=60, deadline=None)
@given(points_strategy, st.floats(0.0, 4.0), st.booleans())
def test_bbox_against_dense_sampling(points, t, closed):
    pts = np.array(points)
    assume(distinct(pts))
    c = spline.build(pts, closed=closed, tension=t)
    box, dense = bbox(c.segments), dense_box(c.segments)
    size = extent(c.segments)
    # the samples lie inside, and miss the extremes by O(h^2)
    assert (box[:2] <= dense[:2] + 1e-12 * size).all() and (
        box[2:] >= dense[2:] - 1e-12 * size
    ).all()
    np.testing.assert_allclose(box, dense, atol=1e-6 * size)


@settings(max_examples=60, deadline=None)
@given(points_strategy, st.floats(0.0, 4.0), st.floats(0, 2 * np.pi))
def test_area_and_bbox_invariant_under_translation_and_rotation(points, t, angle):
    pts = np.array(points)
    assume(distinct(pts))
    c = spline.build(pts, closed=True, tension=t)
    seg = c.segments
    area, box = signed_area(seg), bbox(seg)
    size = extent(seg)
    length = float(np.abs(np.diff(seg, axis=1)).sum())  # a bound of the curve's length
    offset = np.array([1e8, -1e8])
    moved = seg + offset
    # moving the control points rounds them by spacing(1e8) / 2: the area moves by at
    # most that times the length, nothing else
    assert abs(signed_area(moved) - area) <= 2 * np.spacing(1e8) * length
    np.testing.assert_allclose(bbox(moved), box + np.tile(offset, 2), atol=2 * np.spacing(1e8))
    turned = rotate(seg, angle)
    assert signed_area(turned) == pytest.approx(area, rel=1e-12, abs=1e-12 * size**2)
    np.testing.assert_allclose(bbox(turned), dense_box(turned, 4001), atol=1e-5 * size)
    quarter = rotate(seg, np.pi / 2)  # exact on the box: (x, y) -> (-y, x)
    np.testing.assert_allclose(bbox(quarter), [-box[3], box[0], -box[1], box[2]], atol=1e-13 * size)


def test_contains_polygon_hand_cases():
    square = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], dtype=float)
    for t in (0.0, 0.5, 1.0, 2.0, 2.9):
        c = spline.build(square, closed=True, tension=t)
        assert contains_polygon(c.segments, c.points, simple=True, tolerance=1e-6)
    dart = np.array([[0, 0], [2, 0], [2, 2], [1, 0.5], [0, 2]], dtype=float)
    smooth = spline.build(dart, closed=True)
    assert not contains_polygon(smooth.segments, dart, simple=True, tolerance=1e-6)
    polygon = spline.build(dart, closed=True, tension=0.0)
    assert contains_polygon(polygon.segments, dart, simple=True, tolerance=1e-6)
    # a corner at the reflex point only: the curve bulges out of every edge
    kinked = spline.build(dart, closed=True, tension=[1, 1, 1, 0, 1])
    assert contains_polygon(kinked.segments, dart, simple=True, tolerance=1e-6)
    # a curve that is not simple holds no polygon
    assert not contains_polygon(smooth.segments, dart, simple=False, tolerance=1e-6)


def test_segment_inside_its_edge():
    # bias 'none' with long tangents: segments loop over to the inner side of their edges
    square = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], dtype=float)
    c = spline.build(square, closed=True, bias="manual", bias_value=0.9)
    inner = fine_covers(c, square)
    assert inner is not None
    assert contains_polygon(c.segments, square, simple=True, tolerance=1e-6) == inner


def fine_covers(curve, polygon, tol=1e-8):
    """shapely's verdict on a fine flattening, or None when too close to call."""
    region = shapely.Polygon(flatten(curve.segments, tol).points)
    if not region.is_valid:
        return None
    edges = shapely.LineString(np.concatenate([polygon, polygon[:1]]))
    size = extent(curve.segments)
    wide = region.buffer(1e-6 * size).covers(edges)
    narrow = region.buffer(1e-7 * size).covers(edges)
    return wide if wide == narrow else None


@settings(max_examples=40, deadline=None)
@given(
    st.lists(st.floats(0.3, 1.0), min_size=3, max_size=9),
    st.lists(st.sampled_from([0.0, 0.5, 1.0, 2.0, 2.5]), min_size=9, max_size=9),
    st.floats(0, 6),
)
def test_contains_polygon_agrees_with_shapely(radii, tensions, phase):
    n = len(radii)
    pts = ring(n, phase) * np.array(radii)[:, None]
    c = spline.build(pts, closed=True, tension=tensions[:n])
    expected = fine_covers(c, c.points)
    assume(expected is not None)
    simple = shapely.LineString(flatten(c.segments, 1e-8).points).is_simple
    assert contains_polygon(c.segments, c.points, simple=simple, tolerance=1e-8) == expected


def test_a_set_is_judged_curve_by_curve():
    """contains_each and signed_areas over a set of closed curves (both orientations,
    offsets of 1e6, tension 0 corners): each curve's answer alone, and shapely's verdict on
    a fine flattening where it can tell."""
    from spline.analysis.shape import shape_of
    from spline.region import contains_each, signed_areas

    rng = np.random.default_rng(12)
    curves = []
    for k in range(300):
        n = int(rng.integers(3, 10))
        pts = ring(n, rng.uniform(0, 6)) * rng.uniform(0.3, 1.0, n)[:, None]
        pts = pts[::-1] if k % 2 else pts
        pts = pts + 1e6 if k % 5 == 0 else pts
        curves.append(spline.build(pts, closed=True, tension=float(rng.choice([0, 0.5, 1, 2.5]))))
    seg = np.concatenate([c.segments for c in curves])
    offsets = np.concatenate([[0], np.cumsum([len(c.segments) for c in curves])])
    sh = shape_of(seg)
    simple = np.array([shapely.LineString(flatten(c.segments, 1e-8).points).is_simple
                       for c in curves])  # fmt: skip
    area = signed_areas(sh, offsets)
    got = contains_each(seg, sh, offsets, np.concatenate([c.points for c in curves]), simple,
                        np.full(len(curves), 1e-8), area)  # fmt: skip
    told = 0
    for j, c in enumerate(curves):
        assert area[j] == signed_area(c.segments)
        reference = shapely.Polygon(flatten(c.segments, 1e-9).points).area
        assert abs(abs(area[j]) - reference) <= 1e-6 * reference
        assert got[j] == contains_polygon(c.segments, c.points, simple=bool(simple[j]),
                                          tolerance=1e-8)  # fmt: skip
        expected = fine_covers(c, c.points) if abs(c.points).max() < 1e3 and simple[j] else None
        if expected is not None:
            assert got[j] == expected
            told += 1
    assert told > 100 and 0 < got.sum() < len(curves)
