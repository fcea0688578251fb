"""Crossings between curves (spline.report.between) against shapely on dense samples."""

from __future__ import annotations

import numpy as np
import pytest
import shapely
import shapely.ops
from hypothesis import assume, example, given, settings
from hypothesis import strategies as st

from spline import build
from spline.report import between
from spline.sample import per_segment


def dense(curve) -> shapely.LineString:
    return shapely.LineString(per_segment(curve.segments, 3000).points)


@settings(max_examples=40, deadline=None)
@given(
    st.lists(st.tuples(st.floats(0, 10), st.floats(0, 10)), min_size=3, max_size=7),
    st.lists(st.tuples(st.floats(0, 10), st.floats(0, 10)), min_size=3, max_size=7),
)
@example(p=[(0.0, 1.0), (0.0, 4.0), (2.0, 0.0)],  # two curves grazing near (-0.065, 4.018)
         q=[(0.0, 1.0), (1.192092896e-07, 4.0), (2.0, 0.0)])  # fmt: skip
# a lens 0.01 long and 5e-5 thin along the x axis: 300 samples a segment put a crossing
# 1.2e-3 from the found one, the curves 5e-5 apart between them; 3,000 do not
@example(p=[(0.0, 1.0), (0.0, 0.0), (1.0, 0.0), (2.0, 0.0)],
         q=[(0.0, 6.1875), (1.0, 0.0), (4.0, 6.0), (0.0, 0.0)])  # fmt: skip
def test_pairs_and_points_are_those_of_dense_flattenings(p, q):
    assume(len(set(p)) == len(p) and len(set(q)) == len(q))
    a, b = build(np.array(p), bias="none"), build(np.array(q), bias="none")
    for c in (a, b):
        if np.ptp(c.segments.reshape(-1, 2), axis=0).min() < 1e-3:
            return  # nearly straight: tangency is within sampling error
    found = between([a, b])
    la, lb = dense(a), dense(b)
    meet = la.intersection(lb)
    want = shapely.get_coordinates(meet)
    if (shapely.get_type_id(shapely.get_parts(meet)) != 0).any():
        return  # the curves share a stretch (an overlap): no points to compare
    if not found:
        # apart: the dense lines keep apart too, unless they graze within sampling error
        assert len(want) == 0 or la.distance(lb) < 1e-6
        return
    (f,) = found
    assert (f.first, f.second) == (0, 1)
    for x in f.points:  # every reported point is on both curves
        assert la.distance(shapely.Point(x)) < 1e-4 and lb.distance(shapely.Point(x)) < 1e-4
    for x in want:  # every crossing of the dense lines is reported
        near = np.hypot(*(f.points - x).T)
        if near.min() < 1e-3:
            continue
        # or it lies on a stretch where the curves graze, within sampling error of each
        # other all the way to a reported point: one touch, placed anywhere along it
        y = f.points[np.argmin(near)]
        ends = sorted((la.project(shapely.Point(x)), la.project(shapely.Point(y))))
        stretch = shapely.get_coordinates(shapely.ops.substring(la, *ends))
        assert lb.distance(shapely.points(stretch)).max() < 1e-5


def test_far_curves_are_not_paired_and_points_are_exact():
    a = build([[0, 0], [1, 1], [2, 0], [3, 1]])
    b = build([[0, 1], [1, 0], [2, 1], [3, 0]])
    far = build([[100, 100], [101, 101], [102, 100]])
    (f,) = between([a, far, b])
    assert (f.first, f.second) == (0, 2)
    np.testing.assert_allclose(f.points[:, 1], 0.5, atol=1e-12)  # the curves mirror in y = 0.5


def test_a_set_of_one_has_no_pairs_and_bad_input_is_refused():
    from spline import SplineError

    assert between([build([[0, 0], [1, 1]])]) == []
    with pytest.raises(SplineError):
        between([np.zeros((1, 4, 2))])  # type: ignore[list-item]


def test_a_shared_stretch_is_given_by_its_two_ends():
    """Two curves that share a stretch (a border of two countries, a line drawn twice) meet
    along it: the pair lists where the stretch begins and ends, not every vertex of the
    flattenings along it (over a thousand for these).  Expected by hand: a curve and its
    copy share all of it, from its first point to its last; a ring and its copy share a
    ring, one point of it (a copy wound the other way: the test after this one); the
    third pair shares the first segment of the wave and then
    parts, its ends (0, 0) and (1, 1) shared and Newton refining nothing along it."""
    wave = np.array([[0, 0], [1, 1], [2, 0], [3, 1]], float)
    square = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], float)
    (same,) = between([build(wave, bias="none"), build(wave, bias="none")])
    assert sorted(same.points.round(9).tolist()) == [[0, 0], [3, 1]]
    (ring,) = between([build(square, closed=True), build(square, closed=True)])
    assert len(ring.points) == 1
    on = dense(build(square, closed=True))
    assert on.distance(shapely.Point(ring.points[0])) < 1e-9
    line = build(np.array([[0, 0], [1, 1]], float), bias="none")
    straight = build(np.array([[0, 0], [1, 1], [2, 2]], float), bias="none")
    (part,) = between([line, straight])
    assert sorted(part.points.round(6).tolist()) == [[0, 0], [1, 1]]  # within the grid


def test_a_copy_wound_the_other_way_shares_it_too():
    """A curve and its reverse, a ring and its reverse (a hole and the island that fills
    it, under RFC 7946's winding): built from the same points, their segments are one
    within rounding, but their flattenings are not, and crossed at every vertex (412 and
    407 points before).  Expected by hand: the two ends of the line, one point of the
    ring."""
    wave = np.array([[0, 0], [1, 1], [2, 0], [3, 1], [4, 0]], float)
    (line,) = between([build(wave), build(wave[::-1])])
    assert sorted(line.points.round(12).tolist()) == [[0, 0], [4, 0]]
    square = np.array([[20, 0], [30, 0], [30, 10], [20, 10]], float)
    (ring,) = between([build(square, closed=True), build(square[::-1], closed=True)])
    assert len(ring.points) == 1
    assert dense(build(square, closed=True)).distance(shapely.Point(ring.points[0])) < 1e-9


def test_a_border_of_two_countries_is_given_by_where_they_part():
    """Two rings that share a border of 60 points with float coordinates, wound against
    each other.  A segment between border points i and i + 1 has the same tangents on
    both rings when its four neighbours are border points (i = 1 to 57): the stretch they
    share runs from border point 1 to border point 58, and the rings part on the border's
    first and last segments.  So the points are those two, and where the parting segments
    cross or touch; none lies inside the stretch (1,504 did, a crossing of the two
    flattenings at nearly every vertex)."""
    rng = np.random.default_rng(5)
    t = np.linspace(0.0, 1.0, 60)
    shift = np.array([123.456, 45.678])
    border = np.column_stack([t * 10, np.sin(t * 7) + rng.normal(0, 0.05, 60)]) + shift
    top = np.column_stack([np.linspace(10, 0, 20), 5 + rng.normal(0, 0.2, 20)]) + shift
    bottom = np.column_stack([np.linspace(10, 0, 20), -5 + rng.normal(0, 0.2, 20)]) + shift
    north = build(np.concatenate([border, top[1:-1]]), closed=True)
    south = build(np.concatenate([border[::-1], bottom[::-1][1:-1]]), closed=True)
    (f,) = between([north, south])
    listed = f.points.tolist()
    assert border[1].tolist() in listed and border[-2].tolist() in listed
    assert not np.isin(f.on_first, np.arange(2, 57)).any()  # north's segment i: border i, i + 1
    for x in f.points:  # and each is on both rings
        for c in (north, south):
            assert dense(c).distance(shapely.Point(x)) < 1e-6


def test_a_branch_crossing_a_shared_stretch_is_listed():
    """The second curve runs back along the first, then turns and crosses it: the stretch
    is given by its ends, and the crossing of the turned branch with the stretch is
    listed too (expected: where the dense flattening of the first curve meets that of the
    branch alone, found by shapely)."""
    a = np.array([[0, 0], [1, 1], [2, 0], [3, 1], [4, 0], [5, 1], [6, 0]], float)
    back = np.concatenate([a[::-1], [[0, -1], [3.5, -1], [3.5, 3]]])  # a's flattening crosses
    ahead = np.concatenate([a, [[6, -1], [3.5, -1], [3.5, 3]]])  # the same vertices: GEOS
    for b, turn in ((back, [0.0, 0.0]), (ahead, [6.0, 0.0])):  # gives an overlap, no points
        first, second = build(a), build(b)
        (f,) = between([first, second])
        tail = shapely.LineString(per_segment(second.segments[6:], 300).points)
        meet = shapely.get_coordinates(dense(first).intersection(tail))
        want = meet[np.hypot(*(meet - turn).T) > 1e-6]  # where it turns: the stretch's end
        assert len(want) == 1
        assert np.hypot(*(f.points - want[0]).T).min() < 1e-4
        assert [0.0, 0.0] in f.points.tolist() and [6.0, 0.0] in f.points.tolist()
        assert len(f.points) == 3


def test_whether_two_curves_touch_does_not_depend_on_the_rest_of_the_set():
    """Two islets of side 1e-3 beside a coast 20 wide: 2e-5 apart they are apart (twice the
    tolerance of the pair's own box is about 4e-9), with or without the coast in the set,
    whose extent makes the flattening's tolerance about 3e-5 (they touched within it
    before); 1e-10 apart they touch, with or without it."""
    t = np.linspace(0.0, 2.0 * np.pi, 40)[:-1]
    coast = build(np.column_stack([10 * np.cos(t), 10 * np.sin(t)]), closed=True)

    def islet(x0):  # tension 0: the square itself
        return build(np.array([[x0, 0], [x0 + 1e-3, 0], [x0 + 1e-3, 1e-3], [x0, 1e-3]]),
                     closed=True, tension=0)  # fmt: skip

    for gap, touch in ((2e-5, False), (1e-10, True)):
        a, b = islet(20.0), islet(20.0 + 1e-3 + gap)
        for curves in ([a, b], [a, b, coast], [coast, a, b]):
            found = [
                f
                for f in between(curves)
                if {f.first, f.second} == {curves.index(a), curves.index(b)}
            ]
            assert bool(found) == touch
            if touch:  # on both squares' facing sides, x = 20.001 and 20.001 + 1e-10
                (f,) = found
                assert np.abs(f.points[:, 0] - (20.001 + gap / 2)).max() < 1e-9


def test_curves_nearly_tangent_touch_whatever_else_the_set_holds():
    """Two circles of radius 1, 1.7e-7 apart at their nearest (outside each other, each of
    8 points, their vertices at other angles), and a line far away that widens the set's
    tolerance to about 1.5e-4: their reach (twice the tolerance at the pair's own size,
    about 9e-6) holds them, alone or not.  Found by the nearest points of the Béziers:
    projecting in turn alone crawls along two curves this parallel."""
    t = np.linspace(0.0, 2.0 * np.pi, 9)[:-1]
    left = build(np.column_stack([np.cos(t + np.pi / 8), np.sin(t + np.pi / 8)]), closed=True)
    ring = np.column_stack([np.cos(t + 0.3), np.sin(t + 0.3)])
    dense_left = shapely.LineString(per_segment(left.segments, 4000).points)
    lo, hi = 1.9, 2.1  # the shift at which dense samplings of the two meet, by bisection
    for _ in range(50):
        mid = (lo + hi) / 2
        moved = build(ring + [mid, 0.0], closed=True)
        meets = dense_left.intersects(shapely.LineString(per_segment(moved.segments, 4000).points))
        lo, hi = (mid, hi) if meets else (lo, mid)
    right = build(ring + [hi + 1.7e-7, 0.0], closed=True)
    far = build(np.array([[300.0, 0.0], [301.0, 1.0], [302.0, 0.0]]))
    for curves in ([left, right], [left, right, far]):
        found = [(f.first, f.second) for f in between(curves)]
        assert found == [(0, 1)]
