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
    return shapely.LineString(per_segment(curve.segments, 300).points)


@settings(max_examples=40, deadline=None)
@given(
    st.lists(st.tuples(st.floats(0, 10), st.floats(0, 10)), min_size=3, max_size=7),
    st.lists(st.tuples(st.floats(0, 10), st.floats(0, 10)), min_size=3, max_size=7),
)
@example(p=[(0.0, 1.0), (0.0, 4.0), (2.0, 0.0)],  # two curves grazing near (-0.065, 4.018)
         q=[(0.0, 1.0), (1.192092896e-07, 4.0), (2.0, 0.0)])  # fmt: skip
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
    ring, one point of it (a copy wound the other way has other vertices: the module's
    limits); the third pair shares the first segment of the wave and then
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
