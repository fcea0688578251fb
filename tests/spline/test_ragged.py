"""spline.ragged.smooth: shapely geometry arrays in and out, each ring and line as built alone."""

from __future__ import annotations

import numpy as np
import pytest
import shapely

from spline import SplineError, build
from spline.ragged import smooth
from spline.sample import flatten, per_segment

SQUARE = [(0, 0), (4, 0), (4, 4), (0, 4)]
HOLE = [(1, 1), (1, 2), (2, 2), (2, 1)]


def test_polygons_keep_their_holes_and_each_ring_is_its_curve():
    polygons = [shapely.Polygon(SQUARE, [HOLE]), shapely.Polygon([(9, 9), (12, 9), (10, 11)])]
    out = smooth(polygons, per_segment=5, tension=1.5)
    assert [len(g.interiors) for g in out] == [1, 0] and all(g.is_valid for g in out)
    want = per_segment(build(SQUARE, closed=True, tension=1.5).segments, 5).points
    np.testing.assert_array_equal(np.array(out[0].exterior.coords), want)
    want = per_segment(build(HOLE, closed=True, tension=1.5).segments, 5).points
    np.testing.assert_array_equal(np.array(out[0].interiors[0].coords), want)
    # the area shrinks by the hole, as the polygon's
    assert out[0].area == pytest.approx(
        shapely.Polygon(out[0].exterior).area - shapely.Polygon(out[0].interiors[0]).area
    )


def test_lines_and_multi_forms_keep_their_structure():
    lines = [shapely.LineString([(0, 0), (1, 1), (2, 0)]), shapely.LineString([(5, 5), (6, 7)])]
    out = smooth(lines, tolerance=1e-3)
    for g, src in zip(out, lines, strict=True):
        want = flatten(build(np.array(src.coords)).segments, 1e-3).points
        np.testing.assert_array_equal(np.array(g.coords), want)
    multi = [shapely.MultiPolygon([shapely.Polygon(SQUARE, [HOLE]), shapely.Polygon(
        [(9, 9), (12, 9), (10, 11)])])]  # fmt: skip
    (g,) = smooth(multi)
    assert g.geom_type == "MultiPolygon" and [len(p.interiors) for p in g.geoms] == [1, 0]


def test_a_degenerate_ring_is_refused_by_its_number():
    two = shapely.Polygon([(0, 0), (1, 0), (1, 0), (0, 0)])  # two distinct points
    with pytest.raises(SplineError, match="line or ring 1: .*at least 3 distinct points"):
        smooth([shapely.Polygon(SQUARE), two])
    with pytest.raises(SplineError, match="not both"):
        smooth([shapely.Polygon(SQUARE)], per_segment=3, tolerance=0.1)
