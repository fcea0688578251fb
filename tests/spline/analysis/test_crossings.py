"""Self-intersections: known crossings, loops, overlaps; shapely on fine flattenings."""

import numpy as np
import pytest
import shapely
from exact_loops import exact_loop_size
from hypothesis import assume, example, given, settings
from hypothesis import strategies as st

import spline
from spline.analysis.crossings import GATE, loops, refine, region_covers, self_intersections
from spline.analysis.crossings.outline import turns_back
from spline.region import extent
from spline.sample import flatten

# point symmetric segments 2 and 5 both pass through the origin at s = 1/2
EIGHT = [[1, 1], [2, 0], [1, -1], [-1, 1], [-2, 0], [-1, -1]]


def bezier(seg, s):
    p0, c1, c2, p1 = seg
    s = np.asarray(s, dtype=float)[:, None]
    u = 1 - s
    return u**3 * p0 + 3 * u * u * s * c1 + 3 * u * s * s * c2 + s**3 * p1


def tangent(seg, s):
    p0, c1, c2, p1 = seg
    d = 3 * ((c1 - p0) * (1 - s) ** 2 + 2 * (c2 - c1) * (1 - s) * s + (p1 - c2) * s**2)
    return d / np.hypot(*d)


def found(curve, tol=None):
    size = extent(curve.segments)
    return self_intersections(curve.segments, curve.closed, tol or 1e-6 * size, size)


def fine_crossings(curve, tol):
    """Crossing points of a fine flattening, by shapely alone (test-only reference)."""
    pts = flatten(curve.segments, tol).points
    keep = np.ones(len(pts), dtype=bool)
    keep[1:] = np.any(pts[1:] != pts[:-1], axis=1)
    noded = shapely.get_parts(shapely.node(shapely.LineString(pts[keep])))
    ends = np.concatenate([shapely.get_coordinates(shapely.get_point(noded, e)) for e in (0, -1)])
    uniq, count = np.unique(ends, axis=0, return_counts=True)
    return uniq[count >= 3]  # a crossing ends two pieces and starts two; an end touching, 3


def split(seg, t):
    """de Casteljau: one segment (4, 2) as two, the same curve."""
    p0, c1, c2, p1 = seg
    a, b, c = p0 + (c1 - p0) * t, c1 + (c2 - c1) * t, c2 + (p1 - c2) * t
    d, e = a + (b - a) * t, b + (c - b) * t
    f = d + (e - d) * t
    return np.array([[p0, a, d, f], [f, e, c, p1]])


def test_figure_eight_has_one_crossing_at_its_centre():
    c = spline.build(EIGHT, closed=True)
    hit = found(c)
    assert hit.point.shape == (1, 2)
    np.testing.assert_allclose(hit.point[0], [0.0, 0.0], atol=1e-9)
    assert (hit.first[0], hit.second[0]) == (2, 5)
    np.testing.assert_allclose([hit.s[0], hit.u[0]], [0.5, 0.5], atol=1e-9)
    assert not hit.overlap


@pytest.mark.parametrize("tol", [1e-2, 1e-4, 1e-8])
def test_figure_eight_is_refined_whatever_the_flattening(tol):
    hit = found(spline.build(EIGHT, closed=True), tol)
    np.testing.assert_allclose(hit.point, [[0.0, 0.0]], atol=1e-9)


@pytest.mark.parametrize("offset", [1e3, -1e6, 1e8])
def test_translation_moves_the_crossing_only(offset):
    c = spline.build(EIGHT, closed=True)
    size = extent(c.segments)
    hit = self_intersections(c.segments + offset, True, 1e-6 * size, size)
    assert len(hit.point) == 1
    # the centre to the rounding of the shifted coordinates
    np.testing.assert_allclose(hit.point[0] - offset, [0.0, 0.0], atol=4 * abs(np.spacing(offset)))


def test_simple_curves_have_none():
    theta = 2 * np.pi * np.arange(40) / 40
    circle = spline.build(np.c_[np.cos(theta), np.sin(theta)], closed=True)
    wobbly = spline.build(
        np.c_[np.cos(theta), np.sin(theta)] * (1 + 0.2 * np.sin(5 * theta))[:, None], closed=True
    )
    for c in (
        circle,
        wobbly,
        spline.build([[0, 0], [1, 0]]),
        spline.build([[0, 0], [1, 1], [2, 0]]),
    ):
        hit = found(c)
        assert len(hit.point) == 0 and not hit.overlap


def test_loop_inside_one_segment_closed_form():
    # symmetric about x = 1/2: s + u = 1, y = 6 s (1 - s) = 0.6 at the crossing
    seg = np.array([[[0, 0], [2, 2], [-1, 2], [1, 0]]], dtype=float)
    index, s, u = loops(seg)
    assert index.tolist() == [0]
    np.testing.assert_allclose([s[0], u[0]], [(1 + np.sqrt(0.6)) / 2, (1 - np.sqrt(0.6)) / 2])
    np.testing.assert_allclose(bezier(seg[0], s), bezier(seg[0], u), atol=1e-14)


def test_tension_8_loops_at_any_flattening():
    # natural case i at tension 8 (> 6): each segment makes a loop
    c = spline.build([[0, 0], [1, 1], [2, 0]], tension=8.0)
    for tol in (0.5, 1e-6):
        hit = found(c, tol)
        assert hit.first.tolist() == hit.second.tolist() == [0, 1]
        for i, s, u, p in zip(hit.first, hit.s, hit.u, hit.point, strict=True):
            np.testing.assert_allclose(bezier(c.segments[i], [s, u]), [p, p], atol=1e-12)
    np.testing.assert_allclose(found(c).point, fine_crossings(c, 1e-9), atol=1e-7)


def test_tiny_single_segment_loop_is_found():
    a = 1e-6  # [0,0],[1,-1],[0,-1],[1,0] is a cusp; this opens a loop of width ~1e-6
    seg = np.array([[[0, 0], [1 + a, -1], [-a, -1], [1, 0]]])
    hit = self_intersections(seg, False, 1e-2, 1.5)
    assert len(hit.point) == 1
    np.testing.assert_allclose(bezier(seg[0], [hit.s[0]]), bezier(seg[0], [hit.u[0]]), atol=1e-12)


def test_a_cusp_is_not_a_crossing():
    # a plain cusp (the discriminant of its float control points is -8.3e-17): its rounded
    # discriminant's root is about 1e-8, which passed the parameter test
    c = spline.build([[0, 0], [1, 1], [3, 0]], bias="none", tension=3.0)
    assert exact_loop_size(c.segments[0]) == 0.0
    assert len(found(c).point) == 0
    # a hundred times smaller and 2,000 away: its control points' rounding makes loops of
    # about their last place, beyond 1e-12 of its size
    far = spline.build([[1800, 1450], [1800.01, 1450.01], [1800.03, 1450]], bias="none",
                       tension=3.0)  # fmt: skip
    assert max(exact_loop_size(s) for s in far.segments) < 64 * np.spacing(1800.0)
    assert len(found(far).point) == 0


def test_loops_below_the_floor_are_cusps():
    # from a cusp ([0,0],[1,1],[0,1],[1,0], zero tangent at s = 1/2) towards a loop, by
    # tiny steps: a loop is a crossing when its arc leaves the floor, judged exactly
    cusp = np.array([[0, 0], [1, 1], [0, 1], [1, 0]], dtype=float)
    loop = np.array([[0, 0], [2, 2], [-1, 2], [1, 0]], dtype=float)
    rng = np.random.default_rng(5)
    eps = 1e-12
    judged = {True: 0, False: 0}
    for step in 10.0 ** rng.uniform(-17, -3, 300) * rng.choice([-1, 1], 300):
        seg = cusp + step * (loop - cusp)
        size = exact_loop_size(seg)
        if eps / 2 < size < 2 * eps:
            continue  # at the floor itself: either answer
        got = len(loops(seg[None], np.array([eps]))[0]) == 1
        assert got == (size > eps), (step, size)
        judged[got] += 1
    assert judged[True] > 50 and judged[False] > 50


@pytest.mark.parametrize("a", [0.003, 0.01, 0.1])
def test_loop_through_a_joint_wider_than_the_tolerance(a):
    # the same loop split in two segments: only the flattening can see it
    seg = np.array([[0, 0], [1 + a, -1], [-a, -1], [1, 0]], dtype=float)
    (i, s, u) = loops(seg[None])
    width = np.ptp(bezier(seg, np.linspace(u[0], s[0], 2001)), axis=0).max()
    tol = width / 3
    for t in (0.3, 0.5, 0.7):
        hit = self_intersections(split(seg, t), False, tol, 1.5)
        assert len(hit.point) == 1
        np.testing.assert_allclose(hit.point[0], bezier(seg, s)[0], atol=1e-12)


def test_loop_through_joints_matches_a_fine_flattening():
    c = spline.build([[0, 0], [2, 0], [2, 1], [1, 1], [1, -1]])
    hit = found(c)
    assert len(hit.point) == 1 and (hit.first[0], hit.second[0]) == (0, 3)
    np.testing.assert_allclose(hit.point, fine_crossings(c, 1e-10), atol=1e-8)
    p = bezier(c.segments[0], hit.s)[0]
    np.testing.assert_allclose(p, bezier(c.segments[3], hit.u)[0], atol=1e-12)


def test_a_coarse_gate_that_crosses_leaves_the_answer_to_the_pairs():
    # a C shape: an outer arc in steps of 60 degrees, an inner one 0.1 inside it in steps
    # of 10; the coarse gate's chords of the outer arc cut the inner one, the curve does not
    a, b = np.radians(np.arange(0, 301, 60.0)), np.radians(np.arange(0, 301, 10.0))
    outer, inner = np.c_[np.cos(a), np.sin(a)], 0.9 * np.c_[np.cos(b), np.sin(b)][::-1]
    c = spline.build(np.concatenate([outer, inner]), closed=True)
    tol = 1e-3
    assert not shapely.LineString(flatten(c.segments, GATE * tol).points).is_simple
    assert shapely.LineString(flatten(c.segments, 1e-9).points).is_simple
    hit = self_intersections(c.segments, True, tol, extent(c.segments))
    assert len(hit.point) == 0 and not hit.overlap


def test_whether_the_flattening_turns_back_is_the_fine_ones():
    # an S whose middle lies on its chord's line behind its start: cut in two (the coarse
    # gate's flattening) it runs out along the line and back; cut in 16 it does not
    seg = np.array([[[0.0, 0.0], [-2.0, 1.0], [-2.0, -1.0], [1.0, 0.0]]])
    tol = 0.0125
    coarse, fine = flatten(seg, GATE * tol).points, flatten(seg, tol).points
    assert len(coarse) == 3 and turns_back(coarse, False)
    assert len(fine) == 17 and not turns_back(fine, False)
    assert not self_intersections(seg, False, tol, 3.0).overlap


def test_crossing_at_a_point_visited_twice():
    # the closed curve passes through (0, 0) twice: a crossing at a joint
    c = spline.build(
        [[1, 1], [2, 0], [1, -1], [0, 0], [-1, 1], [-2, 0], [-1, -1], [0, 0]], closed=True
    )
    assert c.dropped == ()
    hit = found(c)
    np.testing.assert_allclose(hit.point, [[0.0, 0.0]], atol=1e-12)


def test_open_curve_returning_to_its_start_touches_itself():
    theta = 2 * np.pi * np.arange(9) / 8
    c = spline.build(np.c_[np.cos(theta), np.sin(theta)])
    hit = found(c)
    np.testing.assert_allclose(hit.point, [[1.0, 0.0]], atol=1e-15)
    assert (hit.first[0], hit.s[0], hit.second[0], hit.u[0]) == (0, 0.0, 7, 1.0)


def test_tangential_touch():
    # two round lobes touching at the origin (y -> -y symmetric pieces, same tangent)
    c = spline.build(
        [[1, 1], [2, 0], [1, -1], [0, 0], [-1, -1], [-2, 0], [-1, 1], [0, 0]], closed=True
    )
    assert c.dropped == ()
    hit = found(c)
    np.testing.assert_allclose(hit.point, [[0.0, 0.0]], atol=1e-12)


@pytest.mark.parametrize("reach", [1000.0, 3000.0, 30000.0])
def test_a_hairpin_that_grazes_within_the_tolerance_is_no_overlap(reach):
    """The strands of a hairpin pass 3.4e-6 apart (shapely at 400,000 samples a segment)
    and part as the square of the arc: no stretch is traced twice.  Far end points make
    the tolerance larger than that gap; the curve was then said to overlap, at 3,000
    and not at 1,000 (a newcomer's trial).  Its one crossing stays."""
    pts = [[-reach, 0], [-0.356, 0.078], [-0.529, -0.118], [-0.660, -0.160],
           [-0.290, -0.078], [-0.288, -0.079], [reach, 0.3 * reach]]  # fmt: skip
    hit = found(spline.build(pts))
    assert not hit.overlap
    np.testing.assert_allclose(hit.point, [[-0.66480965, -0.16081469]], atol=1e-7)


def test_retraced_stretches_are_overlaps():
    back = found(spline.build([[0, 0], [2, 0], [1, 0]]))  # goes out along the x axis and back
    assert back.overlap and len(back.point) == 0
    straight = found(spline.build([[0, 0], [1, 0], [2, 0]], tension=7.0))  # turns back twice
    assert straight.overlap
    assert not found(spline.build([[0, 0], [1, 0], [2, 0]])).overlap
    # a lone segment turning back twice: floating noding fails on this retrace
    twice = found(spline.build([[0.0, -2.0], [-3.0, 0.0]], tangents="bisector", tension=8.0))
    assert twice.overlap and len(twice.point) == 0


def test_refine_converges_from_a_rough_start():
    c = spline.build(EIGHT, closed=True)
    i, s, j, u, ok = refine(
        c.segments,
        True,
        np.array([2, 1]),
        np.array([0.3, 0.9]),
        np.array([5, 4]),
        np.array([0.8, 0.9]),
        4.0,
    )
    assert ok[0] and (i[0], j[0]) == (2, 5)
    np.testing.assert_allclose([s[0], u[0]], [0.5, 0.5], atol=1e-12)


def test_region_covers():
    square = np.array([[0, 0], [2, 0], [2, 2], [0, 2], [0, 0]], dtype=float)
    assert region_covers(square, np.array([[0, 0], [2, 0], [2, 2], [0, 2]]), 1e-12)  # itself
    assert not region_covers(square, np.array([[0, 0], [2, 0], [2.1, 1]]), 1e-12)


@settings(max_examples=40, deadline=None)
@given(
    st.lists(st.tuples(st.floats(-5, 5), st.floats(-5, 5)), min_size=3, max_size=7),
    st.floats(0.5, 3.0),
    st.booleans(),
)
# crossings on one line, whose x coordinates differ only by rounding
@example([(-1.0, 0.0), (2.0, 0.0), (0.0, 0.0), (0.0, -2.0), (0.0, 1.0), (0.0, -1.0)], 1.0, True)
# the first point 3e-62 from the last segment: a touch the flattening misses by rounding
@example([(0.0, 0.0), (-1.0, 0.0), (0.0, 1.0), (0.0, 2.0), (3.0712545795578802e-62, -1.0)],
         1.0, False)  # fmt: skip
def test_same_crossings_as_a_fine_flattening(points, t, closed):
    pts = np.array(points)
    # points apart, or the very same point visited twice
    gap = np.hypot(*(pts[:, None] - pts[None]).transpose(2, 0, 1))[np.triu_indices(len(pts), 1)]
    assume(((gap == 0) | (gap > 0.1)).all())
    assume(np.hypot(*np.diff(np.concatenate([pts, pts[:1]]), axis=0).T).min() > 0.1)
    c = spline.build(pts, closed=closed, tension=t)
    assume((c.kind != 5).all())  # no zero tangent: no kink turning back, tangent to itself
    size = extent(c.segments)
    reference = fine_crossings(c, 1e-8 * size)
    # leave out near-tangencies: crossings closer together than the coarse search sees
    if len(reference) > 1:
        gaps = np.hypot(*(reference[:, None] - reference[None]).transpose(2, 0, 1))
        assume(gaps[np.triu_indices(len(reference), 1)].min() > 1e-3 * size)
    hit = found(c)
    assume(not hit.overlap)
    # leave out crossings at grazing angles too: their place is ill-conditioned
    for i, s, j, u in zip(hit.first, hit.s, hit.second, hit.u, strict=True):
        a, b = tangent(c.segments[i], s), tangent(c.segments[j], u)
        assume(abs(a[0] * b[1] - a[1] * b[0]) > 1e-3)
    if not closed:
        # an open curve's end within rounding of another branch touches it; whether the
        # flattening's edge passes through that very point is rounding's choice: only the
        # end touches the fine flattening sees too are compared
        k = len(c.segments)
        ends = ((hit.first == 0) & (hit.s == 0)) | ((hit.second == k - 1) & (hit.u == 1))
        for x in hit.point[ends]:
            assume(len(reference) and np.hypot(*(reference - x).T).min() <= 1e-6 * size)
    assert len(hit.point) == len(reference)
    if len(reference):
        # match by distance, not by sorting: coordinates equal up to rounding
        # (points on one line) sort in either order
        d = np.hypot(*(hit.point[:, None] - reference[None]).transpose(2, 0, 1))
        assert d.min(axis=0).max() <= 1e-6 * size and d.min(axis=1).max() <= 1e-6 * size
    for i, s, j, u in zip(hit.first, hit.s, hit.second, hit.u, strict=True):
        p, q = bezier(c.segments[i], [s])[0], bezier(c.segments[j], [u])[0]
        assert np.hypot(*(p - q)) <= 1e-10 * size


# a random walk of GPS-like fixes whose segments 7 and 13 cross twice 1.5e-4 apart, at a
# grazing angle of about 1 degree (a lens 2.7e-6 = 6.5 tol wide): the pieces' chords
# there need not cross, and chords meeting once can hide the second crossing, however the
# segments happen to be cut (the search gave 0, 1 or 2 of them as FLAT changed)
LENS = [[15.97608, 72.51953], [16.01476, 72.41012], [15.98681, 72.39288], [16.00487, 72.34119],
        [16.04471, 72.4528], [16.0294, 72.47714], [16.09767, 72.46564], [16.08693, 72.38327],
        [16.00309, 72.36406], [16.00455, 72.27183], [16.05989, 72.24321], [16.06886, 72.24999],
        [16.05301, 72.31757], [16.09238, 72.37356], [16.04441, 72.33983], [15.98437, 72.2292],
        [15.9433, 72.2094], [15.99787, 72.15846], [16.05015, 72.14858],
        [16.06484, 72.1478]]  # fmt: skip


@pytest.mark.parametrize("flat", [0.01, 0.02, 0.04, 0.1])
def test_a_grazing_lens_is_two_crossings_however_the_pieces_fall(monkeypatch, flat):
    import spline.analysis.crossings.pieces as pieces

    c = spline.build(LENS)
    # the lens on fine polylines of the two segments, by shapely (independent of the search)
    s, u = np.linspace(0.0, 0.2, 200_001), np.linspace(0.35, 0.55, 200_001)
    meet = shapely.LineString(bezier(c.segments[7], s)).intersection(
        shapely.LineString(bezier(c.segments[13], u)))  # fmt: skip
    lens = shapely.get_coordinates(meet)
    assert len(lens) == 2 and 1e-4 < np.hypot(*(lens[1] - lens[0])) < 2e-4
    monkeypatch.setattr(pieces, "FLAT", flat)  # every piece within flat of its arc
    monkeypatch.setattr(pieces, "COARSE", flat)
    hit = found(c)
    pair = (hit.first == 7) & (hit.second == 13)
    assert np.count_nonzero(pair) == 2
    got = hit.point[pair][np.argsort(hit.point[pair][:, 0])]
    np.testing.assert_allclose(got, lens[np.argsort(lens[:, 0])], atol=1e-8)


# a random walk whose segments 3 and 13 cross at about 85 degrees, at u = 0.97 of 13:
# cut into few coarse pieces (segment 3 whole), the pair is transversal with meeting
# chords, but Newton's method from where those chords meet leaves segment 13 and is lost;
# transversal pairs start only once both pieces are straight (STRAIGHT) however coarse
# the pieces began
STEEP = [[48.8148, 74.82207], [48.85345, 74.79122], [48.7991, 74.80394], [48.74109, 74.87417],
         [48.74131, 74.95142], [48.80863, 74.95808], [48.7051, 75.00045], [48.68146, 74.97367],
         [48.73059, 74.91666], [48.71843, 74.91419], [48.67965, 74.92543], [48.64719, 74.85481],
         [48.74284, 74.85653], [48.76499, 74.94392], [48.72816, 74.92856], [48.72929, 74.95482],
         [48.73876, 74.99018], [48.73649, 74.92153], [48.75997, 74.87051],
         [48.81015, 74.81006]]  # fmt: skip


@pytest.mark.parametrize("flat", [0.01, 0.04, 0.16, 0.3])
def test_a_steep_crossing_near_a_segment_end_is_found_from_coarse_pieces(monkeypatch, flat):
    import spline.analysis.crossings.pieces as pieces

    c = spline.build(STEEP)
    size = extent(c.segments)
    every = fine_crossings(c, 1e-6 * size)  # the walk's crossings, by shapely alone
    # the crossing on fine polylines of the two segments, by shapely
    t = np.linspace(0.0, 1.0, 200_001)
    meet = shapely.LineString(bezier(c.segments[3], t)).intersection(
        shapely.LineString(bezier(c.segments[13], t)))  # fmt: skip
    expected = shapely.get_coordinates(meet)
    assert len(expected) == 1
    monkeypatch.setattr(pieces, "FLAT", flat)  # every piece within flat of its arc
    monkeypatch.setattr(pieces, "COARSE", flat)
    hit = found(c)
    pair = (hit.first == 3) & (hit.second == 13)
    assert np.count_nonzero(pair) == 1
    assert len(hit.point) == len(every) == 8  # all of the walk's crossings
    # each near one of the flattening's (at an angle a within about 2 tol / sin a: 1e-4
    # leaves room for 1 degree, and the walk's crossings are 2e-3 of its size apart)
    gap = np.hypot(*(hit.point[:, None] - every[None]).transpose(2, 0, 1))
    assert gap.min(axis=0).max() <= 1e-4 * size and gap.min(axis=1).max() <= 1e-4 * size
    np.testing.assert_allclose(hit.point[pair], expected, atol=1e-8)


def test_a_long_flattening_crossing_itself_within_a_run_is_seen_by_its_runs():
    from spline.analysis.crossings import _CHUNK, _runs_crossed

    n = 3 * _CHUNK
    line = np.c_[np.arange(n, dtype=float), np.zeros(n)]
    assert not _runs_crossed(line, np.array([0, n]), np.array([n]))[0]
    looped = line.copy()  # edges (k, k + 1) and (k + 2, k + 3) cross at (k + 1.2, 0.6)
    k = n // 2
    looped[k + 1 : k + 4] = [[k + 2, 1], [k + 2, -1], [k + 1, 1]]
    assert not shapely.LineString(looped).is_simple
    assert _runs_crossed(looped, np.array([0, n]), np.array([n]))[0]
    # two curves side by side: each is judged on its own runs
    both = np.concatenate([line, looped + [0, 5]])
    got = _runs_crossed(both, np.array([0, n, 2 * n]), np.array([n, n]))
    assert got.tolist() == [False, True]


def test_a_crossing_of_two_runs_is_left_to_the_whole_line():
    from spline.analysis.crossings import _CHUNK, _runs_crossed

    # out along y = 0, back along y = 1, and down through the first run
    m = 2 * _CHUNK
    out, back = np.c_[np.arange(m), np.zeros(m)], np.c_[np.arange(m)[::-1], np.ones(m)]
    line = np.concatenate([out, back, [[-1.0, 1.0], [50.5, -1.0]]]).astype(float)
    assert not shapely.LineString(line).is_simple
    assert not _runs_crossed(line, np.array([0, len(line)]), np.array([len(line)]))[0]


def test_asking_runs_first_changes_no_answer(monkeypatch):
    import spline.analysis.crossings as crossings

    walk = np.random.default_rng(5).normal(size=(6000, 2)).cumsum(axis=0)
    c = spline.build(walk)
    with_runs = found(c)
    monkeypatch.setattr(crossings, "_CHUNK", 10**9)
    whole = found(c)
    assert len(whole.point) > 100
    for a, b in zip(with_runs, whole, strict=True):
        np.testing.assert_array_equal(a, b)


def _stopped_walks(count, seed):
    """Walks of 12 unit steps with one point repeated 1e-8 to 1e-3 from where it was (a GPS
    receiver standing still): the short segment, and its neighbours, can loop through it
    at its own size, far below the tolerance."""
    rng = np.random.default_rng(seed)
    for _ in range(count):
        p = np.cumsum(rng.normal(0, 1, (12, 2)) + [1, 0], axis=0)
        k = int(rng.integers(3, 9))
        yield k, np.insert(p, k + 1, p[k] + rng.normal(0, 10.0 ** rng.uniform(-8, -3), 2), 0)


def test_a_loop_through_a_short_segment_is_found_at_its_own_size():
    # reference: shapely on a flattening within 1e-12 of the curve's size, which sees loops
    # of 1e-9 (the tolerance is 1e-6 of it: 1,000 times coarser than the smallest loops)
    looped = 0
    for _, p in _stopped_walks(120, 7):
        c = spline.build(p)
        size = extent(c.segments)
        pts = flatten(c.segments, 1e-12 * size).points
        crossed = not shapely.LineString(pts).is_simple
        looped += crossed
        assert (len(found(c).point) > 0) == crossed
    assert looped >= 3  # the walks do loop at their stops: the test can fail


def test_a_short_segment_makes_its_neighbours_tolerance_finer():
    from spline.analysis.crossings.layout import FLOOR, SHORT, localised, one

    for k, p in _stopped_walks(20, 7):
        c = spline.build(p)
        chord = np.hypot(*(c.segments[:, 3] - c.segments[:, 0]).T)
        tol = 1e-6 * extent(c.segments)
        if chord[k] < tol / 100:  # the repeated point's segment, far below the tolerance
            break
    else:
        raise AssertionError("no walk stood still long enough")
    own = localised(one(len(chord), False, tol, 1.0, 1e-9), c.segments).own_tol
    short = max(SHORT * chord[k], FLOOR * tol)
    assert short < tol
    np.testing.assert_array_equal(own[k - 1 : k + 2], [short] * 3)
    assert (np.delete(own, [k - 1, k, k + 1]) == tol).all()  # elsewhere the curve's, exactly


def test_search_again_sees_a_point_come_to_stand_beside_another():
    from spline.analysis.crossings import search, search_again

    for k, p in _stopped_walks(40, 11):
        moved = p.copy()
        moved[k + 1] = p[k + 1] + [0.3, 0.2]  # before: an ordinary step; after: the stop
        before = spline.build(moved)
        after = spline.build(p)
        size = extent(after.segments)
        first = search(before.segments, False, 1e-6 * size, size)
        again = search_again(first, after.segments, 1e-6 * size, size).crossings
        whole = search(after.segments, False, 1e-6 * size, size).crossings
        assert again.overlap == whole.overlap
        for x, y in zip(again[:5], whole[:5], strict=True):
            np.testing.assert_array_equal(x, y)


def test_a_stop_within_the_slack_is_one_point_and_no_crowd_of_starts():
    from spline.analysis.crossings import search

    rng = np.random.default_rng(21)
    t = np.arange(400.0)
    p = np.c_[1.4 * t + rng.normal(0, 0.5, 400), 30 * np.sin(t / 40) + rng.normal(0, 0.5, 400)]
    p[200:260] = p[200] + rng.normal(0, 1e-7, (60, 2))  # 1e-10 of the size: below the slack
    c = spline.build(p)
    size = extent(c.segments)
    found = search(c.segments, False, 1e-6 * size, size)
    inside = np.hypot(*(found.crossings.point - p[200]).T) < 1e-6
    assert inside.sum() == 1  # the stop's scribble crosses itself, and is one point
    pairs = set(zip(found.starts.i.tolist(), found.starts.j.tolist(), strict=True))
    assert len(found.starts.i) <= 2 * len(pairs)  # not halved on below the slack


# closed curves of two segments, given as segments: both joints are joints of the pair
_LOOP_AT_B = [[[-0.3684840044359287, 0.3912293844102317], [-0.7860192993955446, 0.6564094092591097],
               [3.302661220983132, 0.4952649880817133], [3.303319168919199, 0.49529432431701853]],
              [[3.303319168919199, 0.49529432431701853], [3.3039176721693835, 0.4955604590721811],
               [-0.34560618639099805, 0.15889035446528063],
               [-0.3684840044359287, 0.3912293844102317]]]  # fmt: skip
_TOUCH_AT_B = [[[0.9391361974949868, -2.067733444709965],
                [-0.31155956130700146, -1.4787645109294911],
                [2.2719728719807626, 0.979876994658273], [2.270915077022921, 0.9801415812702987]],
               [[2.270915077022921, 0.9801415812702987], [2.2720079006047893, 0.9797122727352867],
                [0.09841460743667896, -2.5737589286467015],
                [0.9391361974949868, -2.067733444709965]]]  # fmt: skip


@pytest.mark.parametrize("order", [[0, 1], [1, 0]])
def test_a_closed_curve_of_two_segments_is_judged_at_both_joints(order):
    seg = np.array(_LOOP_AT_B)
    joint = seg[0, 3]
    # reference: shapely on the arcs beside the joint, 40,001 points each
    t = np.linspace(0, 1, 40001)
    arcs = [shapely.LineString(bezier(seg[0], 1 - 0.01 * t[::-1])),
            shapely.LineString(bezier(seg[1], 0.01 * t))]  # fmt: skip
    want = [p for p in shapely.get_coordinates(arcs[0].intersection(arcs[1]))
            if np.hypot(*(p - joint)) > 1e-9]  # fmt: skip
    assert len(want) == 1
    size = extent(seg)
    hit = self_intersections(seg[order], True, 1e-6 * size, size)
    np.testing.assert_allclose(hit.point, [want[0]], atol=1e-8)
    # the other joint: one meeting of two branches away from it, whichever the order
    other = np.array(_TOUCH_AT_B)
    size = extent(other)
    hit = self_intersections(other[order], True, 1e-6 * size, size)
    assert len(hit.point) == 1
    assert np.hypot(*(hit.point[0] - other[0, 3])) > 0.5 * size


def test_a_curve_keeps_its_tolerance_where_finer_ones_would_cost_too_much(monkeypatch):
    import importlib

    L = importlib.import_module("spline.analysis.crossings.layout")  # the module, not layout()
    for _, p in _stopped_walks(20, 7):
        c = spline.build(p)
        tol = 1e-6 * extent(c.segments)
        lay = L.one(len(c.segments), False, tol, 1.0, 1e-9)
        if (L.localised(lay, c.segments).own_tol < tol).any():
            break
    else:
        raise AssertionError("no walk with a short segment")
    monkeypatch.setattr(L, "MOST", 100.0)  # the flattening's budget: fewer than it has
    assert (L.localised(lay, c.segments).own_tol == tol).all()
    monkeypatch.setattr(L, "MOST", 1e7)
    monkeypatch.setattr(L, "ALLOW", 0.0)  # no more than it has: a walk gains more
    gained = L.localised(lay, c.segments).own_tol
    from spline.analysis.crossings.outline import piece_counts

    x, y = c.segments[..., 0].T, c.segments[..., 1].T
    fine, coarse = piece_counts(x, y, gained).sum(), piece_counts(x, y, tol).sum()
    assert fine <= 2 * coarse + 1
