"""Convexity on the exact Beziers, cross-checked by shapely on fine flattenings."""

import numpy as np
import pytest
import shapely
from hypothesis import assume, given, settings
from hypothesis import strategies as st

import spline
from spline.analysis.convexity import convex, curvature_signs, joint_turning, segment_turning
from spline.sample import flatten


def ring(n, r=1.0, phase=0.0):
    theta = phase + 2 * np.pi * np.arange(n) / n
    return np.c_[r * np.cos(theta), r * np.sin(theta)]


def hull_gap(curve, tol=1e-7):
    """1 - area / hull area of a fine flattening (shapely, test-only)."""
    pts = flatten(curve.segments, tol).points
    if not curve.closed:
        pts = np.concatenate([pts, pts[:1]])
    poly = shapely.Polygon(pts)
    return poly.is_valid, 1.0 - abs(poly.area) / poly.convex_hull.area


@pytest.mark.parametrize("n", [3, 4, 5, 8, 50])
def test_circle_points_are_convex(n):
    c = spline.build(ring(n), closed=True)
    assert convex(c.segments, True)
    # each segment turns 2 pi / n: the total is one full turn
    np.testing.assert_allclose(segment_turning(c.segments), 2 * np.pi / n, atol=1e-12)


def test_c_shape_is_not_convex():
    theta = np.linspace(0.3, 2 * np.pi - 0.3, 12)
    outer, inner = np.c_[np.cos(theta), np.sin(theta)], 0.6 * np.c_[np.cos(theta), np.sin(theta)]
    c = spline.build(np.concatenate([outer, inner[::-1]]), closed=True)
    assert not convex(c.segments, True)
    assert hull_gap(c)[1] > 0.05


def test_star_is_not_convex():
    star = ring(10) * np.where(np.arange(10) % 2 == 0, 1.0, 0.5)[:, None]
    assert not convex(spline.build(star, closed=True).segments, True)


def test_pentagram_turns_one_way_but_twice():
    pentagram = ring(5)[[0, 2, 4, 1, 3]]
    c = spline.build(pentagram, closed=True)
    signs = curvature_signs(c.segments)
    inner, _ = joint_turning(c.segments, True)
    assert (signs == signs[0]).all() and signs[0] != 0
    assert np.abs(inner).max() < 1e-12  # smooth: the joints do not turn
    np.testing.assert_allclose(abs(segment_turning(c.segments).sum()), 4 * np.pi, atol=1e-9)
    assert not convex(c.segments, True)


def test_square_tension_ladder():
    square = [[0, 0], [1, 0], [1, 1], [0, 1]]
    for t in (0.0, 0.5, 1.0, 2.0, 2.9, 3.0):
        assert convex(spline.build(square, closed=True, tension=t).segments, True), t
    for t in (3.5, 5.0, 6.0, 7.0):
        assert not convex(spline.build(square, closed=True, tension=t).segments, True), t


def test_tension_zero_polygons():
    # tension 0: the curve is the polygon, with corners at the points
    dart = [[0, 0], [2, 0], [2, 2], [1, 0.5], [0, 2]]
    assert not convex(spline.build(dart, closed=True, tension=0.0).segments, True)
    hexagon = ring(6)
    assert convex(spline.build(hexagon, closed=True, tension=0.0).segments, True)
    # collinear points on a side: a straight piece is allowed
    square8 = [[0, 0], [1, 0], [2, 0], [2, 1], [2, 2], [1, 2], [0, 2], [0, 1]]
    assert convex(spline.build(square8, closed=True, tension=0.0).segments, True)


def test_reversed_orientation_is_convex_too():
    c = spline.build(ring(7)[::-1], closed=True)
    assert convex(c.segments, True)
    assert (curvature_signs(c.segments) < 0).all()


def test_open_curves():
    arc = ring(24)[:7]  # a quarter circle and a bit
    assert convex(spline.build(arc).segments, False)
    assert convex(spline.build([[0, 0], [1, 0]]).segments, False)  # a segment
    assert convex(spline.build([[0, 0], [1, 0], [3, 0]]).segments, False)  # straight
    assert not convex(spline.build([[0, 0], [1, 1], [2, 0], [3, -1], [4, 0]]).segments, False)
    # an arc of more than a full turn overlaps its chord region twice
    spiral = np.c_[np.cos(np.linspace(0, 7, 30)), np.sin(np.linspace(0, 7, 30))]
    spiral *= np.linspace(1, 1.3, 30)[:, None]
    assert not convex(spline.build(spiral).segments, False)
    # an open curve on a convex polygon with tension 0: the polygon and its chord
    assert convex(spline.build(ring(6)[:5], tension=0.0).segments, False)


def test_open_curve_whose_ends_meet():
    pts = np.concatenate([ring(8), ring(8)[:1]])
    assert convex(spline.build(pts).segments, False)


@settings(max_examples=60, deadline=None)
@given(
    st.lists(st.floats(0.3, 3.0), min_size=3, max_size=9),
    st.floats(0.5, 2.0),
    st.floats(0.0, 6.0),
    st.booleans(),
)
def test_agrees_with_the_hull_of_a_fine_flattening(radii, t, phase, closed):
    n = len(radii)
    pts = ring(n, phase=phase) * np.array(radii)[:, None]
    c = spline.build(pts, closed=closed, tension=t)
    valid, gap = hull_gap(c)
    # shapely on a flattening: a convex set has no gap; leave the borderline out
    assume(valid or gap > 1e-3)
    assume(gap < 1e-9 or gap > 1e-5)
    assert convex(c.segments, closed) == (valid and gap < 1e-9)


def test_a_set_is_judged_curve_by_curve():
    """convex_each over a set: each curve's answer as it alone gets it, and as shapely's hull
    of its fine flattening has it (open and closed, offsets of 1e8, tension 0 corners)."""
    from spline.analysis.convexity import convex_each
    from spline.analysis.inflection import special_points
    from spline.analysis.shape import shape_of

    rng = np.random.default_rng(3)
    curves = []
    for k in range(400):
        n = int(rng.integers(3, 9))
        radii = rng.uniform(0.3, 3.0, n) if k % 3 else np.ones(n)
        pts = ring(n, phase=rng.uniform(0, 6)) * radii[:, None] + (1e8 if k % 7 == 0 else 0.0)
        closed = bool(k % 2)
        curves.append(spline.build(pts, closed=closed, tension=float(rng.choice([0, 0.5, 1, 2]))))
    seg = np.concatenate([c.segments for c in curves])
    offsets = np.concatenate([[0], np.cumsum([len(c.segments) for c in curves])])
    sh = shape_of(seg)
    bends, stops = special_points(sh)
    owner = np.repeat(np.arange(len(curves)), np.diff(offsets))
    count = np.bincount(owner[bends.segment], minlength=len(curves))
    count += np.bincount(owner[stops.segment], minlength=len(curves))
    got = convex_each(sh, offsets, np.array([c.closed for c in curves]), count)
    alone = [convex(c.segments, c.closed) for c in curves]
    assert got.tolist() == alone
    assert 0 < got.sum() < len(curves)
    checked = 0
    for c, answer in zip(curves, got.tolist(), strict=True):
        if abs(c.points).max() > 1e6:
            continue  # the flattening's hull cannot see 1e-9 at 1e8
        valid, gap = hull_gap(c)
        if (valid or gap > 1e-3) and (gap < 1e-9 or gap > 1e-5):
            assert answer == (valid and gap < 1e-9)
            checked += 1
    assert checked > 100
