"""The geometry report: plain data, the point ladder, the paper's convexity theorem."""

import json

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

import spline
from spline.report import Report, report, segment_info

PLAIN = (bool, int, float, str, type(None))


def assert_plain(value):
    """Only Python scalars, str, None, and lists/tuples/dicts of them (no numpy)."""
    if isinstance(value, dict):
        for key, item in value.items():
            assert type(key) is str
            assert_plain(item)
    elif isinstance(value, list | tuple):
        for item in value:
            assert_plain(item)
    else:
        assert type(value) in PLAIN, (type(value), value)


def ring(n, phase=0.0):
    theta = phase + 2 * np.pi * np.arange(n) / n
    return np.c_[np.cos(theta), np.sin(theta)]


KEYS = {
    "closed", "points", "segments", "dropped", "convex", "simple", "self_intersections",
    "overlap", "inflections", "cusps", "contains_polygon", "length", "area", "orientation", "bbox",
    "tolerance", "segment_info",
}  # fmt: skip


LADDER = [
    ([[0, 0], [1, 0]], False),
    ([[0, 0], [1, 1], [2, 0]], False),
    ([[0, 0], [1, 1], [2, 0]], True),
    ([[0, 0], [1, 0], [1, 1], [0, 1]], False),
    ([[0, 0], [1, 0], [1, 1], [0, 1]], True),
    (ring(40).tolist(), False),
    (ring(40).tolist(), True),
]


@pytest.mark.parametrize(("points", "closed"), LADDER)
def test_point_ladder_plain_data(points, closed):
    c = spline.build(points, closed=closed)
    r = report(c)
    d = r.as_dict()
    assert set(d) == KEYS
    assert_plain(d)
    json.dumps(d)
    n = len(points)
    assert r.points == n and r.segments == (n if closed else n - 1) == len(r.segment_info)
    assert r.closed is closed
    assert (
        (r.area is None) == (r.contains_polygon is None) == (r.orientation is None) == (not closed)
    )
    assert len(r.bbox) == 4 and r.length > 0 and r.tolerance > 0
    # every point lies on the curve: all of these are convex and simple
    assert r.convex and r.simple and r.self_intersections == []
    if closed:
        p = np.array(points, dtype=float)
        turn = np.sum(p[:, 0] * np.roll(p[:, 1], -1) - np.roll(p[:, 0], -1) * p[:, 1])
        assert r.contains_polygon
        assert r.orientation == ("counterclockwise" if turn > 0 else "clockwise")


def test_two_points_are_a_straight_segment():
    r = report(spline.build([[0, 0], [3, 4]]))
    assert r.length == pytest.approx(5.0, rel=1e-12)
    assert r.bbox == (0.0, 0.0, 3.0, 4.0)
    assert r.segment_info[0]["case"] == "degenerate"
    assert r.segment_info[0]["degenerate"] == "collinear"


def test_hand_values_of_a_parabola_pair():
    # P = (0,0), (1,1), (2,0): segment 0 has m0 = (1, 2), m1 = (1, 0), x = y = 1/2,
    # a0 = sqrt(5)/2, a1 = 1/2; at tension 2 both segments are parabolas
    r = report(spline.build([[0, 0], [1, 1], [2, 0]]))
    first = r.segment_info[0]
    assert first["case"] == "i" and first["degenerate"] is None
    assert first["x"] == pytest.approx(0.5) and first["y"] == pytest.approx(0.5)
    a0, a1 = np.sqrt(5) / 2, 0.5
    assert first["b"] == pytest.approx((a0 - a1) / (a0 + a1), rel=1e-14)
    assert first["tension"] == pytest.approx(2 * (a0 + a1) / (2 * np.sqrt(2)), rel=1e-14)
    # the curve is the parabola y = 2x - x^2 on [0, 2] (both halves): area None, box exact
    assert r.area is None
    np.testing.assert_allclose(r.bbox, (0.0, 0.0, 2.0, 1.0), atol=1e-15)
    exact = np.sqrt(5) + np.arcsinh(2) / 2  # arc length of y = 2x - x^2 over [0, 2]
    assert r.length == pytest.approx(exact, rel=1e-12)


def test_circle_points():
    n = 12
    r = report(spline.build(ring(n), closed=True))
    assert r.convex and r.simple and r.contains_polygon
    assert r.inflections == [] and r.cusps == []
    # symmetric case i everywhere: b = 0 and tension 2 a / h = 1 / cos(pi / n)
    for info in r.segment_info:
        assert info["case"] == "i"
        assert info["b"] == pytest.approx(0.0, abs=1e-12)
        assert info["tension"] == pytest.approx(1 / np.cos(np.pi / n), rel=1e-12)
    assert r.area == pytest.approx(np.pi, rel=1e-3)
    assert r.length == pytest.approx(2 * np.pi, rel=1e-3)


def test_figure_eight():
    r = report(spline.build([[1, 1], [2, 0], [1, -1], [-1, 1], [-2, 0], [-1, -1]], closed=True))
    assert not r.simple and not r.convex and r.contains_polygon is False
    assert len(r.self_intersections) == 1
    np.testing.assert_allclose(r.self_intersections[0], (0.0, 0.0), atol=1e-9)


def test_square_at_tension_5_is_not_convex():
    r = report(spline.build([[0, 0], [1, 0], [1, 1], [0, 1]], closed=True, tension=5.0))
    assert not r.convex
    assert len(r.inflections) == 8  # two per segment
    assert {p["segment"] for p in r.inflections} == {0, 1, 2, 3}


def test_cusps_and_inflections_are_located():
    r = report(spline.build([[0, 0], [1, 0], [1, 1], [0, 1]], closed=True, tension=6.0))
    assert [p["segment"] for p in r.cusps] == [0, 1, 2, 3]
    assert r.cusps[0]["s"] == pytest.approx(0.5, abs=1e-12)
    np.testing.assert_allclose(r.cusps[0]["point"], (0.5, -0.75), atol=1e-12)
    assert not r.convex


def test_tension_zero_polygon_length_and_area():
    dart = [[0, 0], [2, 0], [2, 2], [1, 0.5], [0, 2]]
    r = report(spline.build(dart, closed=True, tension=0.0))
    perimeter = 2 + 2 + np.hypot(1, 1.5) * 2 + 2
    assert r.length == pytest.approx(perimeter, rel=1e-12)
    assert r.area == pytest.approx(2.5, rel=1e-14)
    assert r.contains_polygon and r.simple and not r.convex


def test_clockwise_curve():
    r = report(spline.build(ring(8)[::-1], closed=True))
    assert r.orientation == "clockwise" and r.area > 0 and r.convex


def test_degenerate_records_and_dropped_points():
    # (1, 0) has a zero Catmull-Rom tangent: x and y there are NaN -> None
    r = report(spline.build([[0, 0], [0, 0], [1, 0], [0, 0]]))
    assert r.dropped == (1,)
    assert r.segment_info[0]["degenerate"] == "zero-tangent"
    assert r.segment_info[0]["y"] is None
    assert_plain(r.as_dict())


def test_tolerance_is_validated_and_used():
    c = spline.build(ring(5), closed=True)
    with pytest.raises(spline.SplineError, match="`tolerance`"):
        report(c, tolerance=-1.0)
    with pytest.raises(spline.SplineError, match="`tolerance`"):
        report(c, tolerance=float("nan"))
    with pytest.raises(spline.SplineError, match="`curve`"):
        report(c.segments)  # type: ignore[arg-type]
    assert report(c, tolerance=1e-3).tolerance == 1e-3
    default = report(c).tolerance
    b = report(c).bbox
    assert default == pytest.approx(1e-6 * np.hypot(b[2] - b[0], b[3] - b[1]))


def test_report_is_a_frozen_dataclass():
    r = report(spline.build([[0, 0], [1, 1]]))
    assert isinstance(r, Report)
    with pytest.raises(AttributeError):
        r.closed = True  # type: ignore[misc]
    assert segment_info(spline.build([[0, 0], [1, 1]]))[0]["b"] == 0.0


def convex_polygon(angles, radii):
    """A convex polygon: points on an ellipse-like convex curve, in angular order."""
    theta = np.sort(np.array(angles))
    return np.c_[radii[0] * np.cos(theta), radii[1] * np.sin(theta)]


@settings(max_examples=40, deadline=None)
@given(
    st.lists(st.floats(0, 2 * np.pi), min_size=3, max_size=12, unique=True),
    st.tuples(st.floats(0.5, 3), st.floats(0.5, 3)),
    st.floats(0.001, 2.999),
)
def test_paper_theorem_convex_polygons_give_convex_curves(angles, radii, t):
    pts = convex_polygon(angles, radii)
    gaps = np.diff(np.sort(np.concatenate([angles, [min(angles) + 2 * np.pi]])))
    assume(gaps.min() > 1e-2)  # no nearly repeated points
    c = spline.build(pts, closed=True, tension=t)
    r = report(c)
    assert r.convex and r.simple and r.contains_polygon
    assert r.inflections == [] and r.cusps == [] and r.self_intersections == []


def test_records_are_built_on_first_use_from_the_arrays():
    c = spline.build(ring(12) * [1, 3], closed=True, tension=4.5)  # inflections
    r = report(c)
    assert list(r.as_dict()) == list(KEYS_IN_ORDER)
    assert r.segment_info == segment_info(c)
    assert len(r.inflections) == len(r.located[0].s) > 0
    first = r.inflections[0]
    assert first["segment"] == int(r.located[0].segment[0])
    assert first["point"] == tuple(r.located[0].point[0].tolist())
    assert r.cusps == []
    assert r.inflections is r.inflections  # built once


KEYS_IN_ORDER = (
    "closed", "points", "segments", "dropped", "convex", "simple", "self_intersections",
    "overlap", "inflections", "cusps", "contains_polygon", "length", "area", "orientation", "bbox",
    "tolerance", "segment_info",
)  # fmt: skip


def test_a_flattening_over_the_budget_is_made_coarser_and_said(monkeypatch):
    import spline.report as rep
    from spline.sample import piece_counts

    rng = np.random.default_rng(5)
    a = np.sort(rng.uniform(0, 2 * np.pi, 3000))
    r = 1000 * (1 + 0.05 * np.sin(7 * a) + 0.01 * rng.normal(size=a.size))
    c = spline.build(np.c_[r * np.cos(a), r * np.sin(a)], closed=True)
    fine = rep.report(c)
    box = fine.bbox
    size = float(np.hypot(box[2] - box[0], box[3] - box[1]))
    assert fine.tolerance == pytest.approx(1e-6 * size)
    need = float(piece_counts(c.segments, fine.tolerance).sum())
    monkeypatch.setattr(rep, "FLAT_BUDGET", int(need / 4))
    coarse = rep.report(c)
    assert coarse.tolerance > 4 * fine.tolerance  # counts go as 1 / sqrt(tol)
    assert float(piece_counts(c.segments, coarse.tolerance).sum()) + 1 <= need / 4
    assert coarse.simple is False and len(coarse.self_intersections) > 0


def test_polygon_problems_judge_each_polygon_as_alone(monkeypatch):
    """polygon_problems of many polygons (holes inside, outside, crossing the outline, nested,
    MultiPolygons, a part without an outline) in small groups: what shapely says of each
    one's Polygon (or MultiPolygon) of its rings' flattenings, built alone."""
    import shapely

    import spline.report as report
    from spline.analysis.crossings.outline import outline_each
    from spline.report import polygon_problems, set_tolerance

    def alone_problem(rings, ps, es):
        flat = outline_each([r.segments for r in rings], set_tolerance(rings))
        shapes = []
        for k in sorted(set(ps)):
            shell = [f for f, p, e in zip(flat, ps, es, strict=True) if p == k and e]
            holes = [f for f, p, e in zip(flat, ps, es, strict=True) if p == k and not e]
            if len(shell) != 1:
                return "a polygon without one outline"
            shapes.append(shapely.Polygon(shell[0], holes))
        shape = shapes[0] if len(shapes) == 1 else shapely.MultiPolygon(shapes)
        return None if shape.is_valid else shapely.is_valid_reason(shape).split("[")[0].strip()

    rng = np.random.default_rng(8)

    def ring_at(c, r, n=7):
        a = np.sort(rng.uniform(0, 2 * np.pi, n))
        return spline.build(c + r * np.c_[np.cos(a), np.sin(a)], closed=True)

    polygons, parts, outline = [], [], []
    for _ in range(120):
        rings, ps, es = [], [], []
        for part in range(int(rng.integers(1, 3))):
            c = rng.uniform(-20, 20, 2) + 12 * part
            rings.append(ring_at(c, rng.uniform(3, 5)))
            ps.append(part)
            es.append(bool(rng.random() > 0.05))
            for _ in range(int(rng.integers(0, 3))):  # holes: in, across or out of the outline
                rings.append(ring_at(c + rng.uniform(-5, 5, 2), rng.uniform(0.5, 2)))
                ps.append(part)
                es.append(False)
        polygons.append(rings)
        parts.append(ps)
        outline.append(es)
    monkeypatch.setattr(report, "_POLYGON_VERTICES", 20_000)  # many groups
    got = polygon_problems(polygons, parts, outline)
    alone = [alone_problem(r, p, e) for r, p, e in zip(polygons, parts, outline, strict=True)]
    assert got == alone
    kinds = set(got)
    assert None in kinds and "a polygon without one outline" in kinds and len(kinds) >= 4
