"""The pair tests of the crossing search's subdivision (spline/analysis/crossings):
control polygons of pieces, hulls told apart, and pieces on one monotone arc."""

from __future__ import annotations

import numpy as np
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st

from spline.analysis.crossings.layout import one
from spline.analysis.crossings.pieces import controls, end, hulls_apart
from spline.analysis.crossings.subdivide import _lined, _monotone, _Pairs
from spline.bezier import point, power


def _piece(seg: np.ndarray, s0: float, s1: float) -> np.ndarray:
    a = power(seg[None])
    lo, hi = np.array([s0]), np.array([s1])
    ends = [end(a, seg[None], np.array([0]), s, side) for side, s in ((0, lo), (1, hi))]
    return controls(a, lo, hi, ends[0], ends[1])[0]


@settings(max_examples=60, deadline=None)
@given(st.integers(0, 10**6), st.floats(0.0, 0.9), st.floats(0.05, 1.0))
def test_a_pieces_control_polygon_draws_that_piece(seed, s0, h):
    seg = np.random.default_rng(seed).normal(size=(4, 2)) * 10
    s1 = min(s0 + h, 1.0)
    sub = _piece(seg, s0, s1)
    t = np.linspace(0, 1, 9)
    # the sub-piece at t is the segment at s0 + t (s1 - s0): de Casteljau by another road
    assert np.allclose(point(sub[None], t), point(seg[None], s0 + t * (s1 - s0)), atol=1e-11)


def _dense(c: np.ndarray) -> shapely.LineString:
    return shapely.LineString(point(c[None], np.linspace(0, 1, 4001))[0])


def test_hulls_told_apart_do_not_meet():
    rng = np.random.default_rng(11)
    told = met = 0
    for offset in np.linspace(0.0, 2.0, 300):
        a = np.cumsum(rng.normal(size=(4, 2)) * [1.0, 0.2], axis=0)
        b = a[::-1] + [0.0, offset] + rng.normal(size=(4, 2)) * 0.1  # a near strand, back
        apart = hulls_apart(a[None], b[None], np.array([1e-9]))[0]
        meet = _dense(a).intersects(_dense(b))
        if apart:  # the pieces themselves lie farther apart than the slack
            assert _dense(a).distance(_dense(b)) > 1e-9
        assert not (meet and apart)
        told, met = told + apart, met + meet
    assert told > 50 and met > 20  # both kinds were tried


def test_two_strands_closer_than_their_capsules_are_apart():
    # an arc bowed by 0.2025 (its capsule's radius, B'' being constant) and the arc run
    # back 0.3 above it: the capsules meet (0.3 < 0.405), the control polygons do not
    a = np.array([[0.0, 0.0], [1.0, 0.27], [2.0, 0.27], [3.0, 0.0]])
    b = a[::-1] + [0.0, 0.3]
    assert _dense(a).distance(_dense(b)) > 0.09
    assert hulls_apart(a[None], b[None], np.array([1e-9])).tolist() == [True]
    # nor do they 0.01 apart when the second one bows the other way
    flipped = a * [1.0, -1.0] - [0.0, 0.01]
    assert hulls_apart(a[None], flipped[None], np.array([1e-9])).tolist() == [True]
    # crossing strands are never apart
    across = a[::-1] * [1.0, -1.0] + [0.0, 0.1]
    assert _dense(a).intersects(_dense(across))
    assert hulls_apart(a[None], across[None], np.array([1e-9])).tolist() == [False]


def _pairs(seg: np.ndarray, i: int, a0: float, a1: float, j: int, b0: float, b1: float) -> _Pairs:
    a = power(seg)
    ends = [end(a[[k]], seg, np.array([k]), np.array([s]), side)
            for k, s, side in ((i, a0, 0), (i, a1, 1), (j, b0, 0), (j, b1, 1))]  # fmt: skip
    return _Pairs(np.array([i]), np.array([a0]), np.array([a1]), np.array([j]), np.array([b0]),
                  np.array([b1]), np.stack(ends, axis=1))  # fmt: skip


def test_pieces_near_a_joint_on_a_monotone_arc_are_one_arc():
    # two segments of one gentle arc: pieces near the joint, not ending at it
    seg = np.array([[[0.0, 0.0], [1.0, 0.3], [2.0, 0.5], [3.0, 0.5]],
                    [[3.0, 0.5], [4.0, 0.5], [5.0, 0.3], [6.0, 0.0]]])  # fmt: skip
    lay = one(2, False, 1e-6, 6.0, 1e-9)
    follows, around = lay.neighbours(np.array([0]), np.array([1]))
    for a0, a1, b0, b1 in ((0.5, 0.9, 0.1, 0.5), (0.0, 0.2, 0.8, 1.0), (0.6, 1.0, 0.0, 0.3)):
        p = _pairs(seg, 0, a0, a1, 1, b0, b1)
        assert _monotone(power(seg), p, follows, around).tolist() == [True]


def test_pieces_that_cross_are_not_one_monotone_arc():
    # a U open along y (monotone there: its strands never meet), and one whose return
    # strand comes back down across the outbound one
    u = np.array([[[0.0, 0.0], [2.0, 0.0], [4.0, 0.0], [4.0, 0.5]],
                  [[4.0, 0.5], [4.0, 1.0], [2.0, 1.0], [0.0, 1.0]]])  # fmt: skip
    crossing = u.copy()
    crossing[1, 2:] = [[2.0, -2.0], [0.0, -1.0]]
    lay = one(2, False, 1e-6, 5.0, 1e-9)
    follows, around = lay.neighbours(np.array([0]), np.array([1]))
    for seg, expected in ((u, True), (crossing, False)):
        p = _pairs(seg, 0, 0.5, 0.9, 1, 0.1, 0.5)
        assert _monotone(power(seg), p, follows, around).tolist() == [expected]
    line_a = shapely.LineString(point(crossing[:1], np.linspace(0.5, 0.9, 200))[0])
    line_b = shapely.LineString(point(crossing[1:], np.linspace(0.1, 0.5, 200))[0])
    assert line_a.intersects(line_b)  # the second one's pieces do cross


def test_around_a_closed_curve_the_wrap_is_an_arc_too():
    # a closed curve's last segment leads into its first: pieces near that joint
    seg = np.array([[[0.0, 0.0], [1.0, 0.3], [2.0, 0.5], [3.0, 0.5]],
                    [[3.0, 0.5], [3.0, 3.0], [-3.0, 3.0], [-3.0, 0.5]],
                    [[-3.0, 0.5], [-2.0, 0.5], [-1.0, 0.3], [0.0, 0.0]]])  # fmt: skip
    lay = one(3, True, 1e-6, 8.0, 1e-9)
    follows, around = lay.neighbours(np.array([0]), np.array([2]))
    assert follows.tolist() == [False] and around.tolist() == [True]
    p = _pairs(seg, 0, 0.0, 0.3, 2, 0.7, 0.95)
    assert _monotone(power(seg), p, follows, around).tolist() == [True]


def test_a_closed_curve_of_two_segments_is_no_monotone_arc_whole():
    # each segment's whole piece: both routes run round the whole curve, back to the start
    seg = np.array([[[0.0, 0.0], [1.0, 1.0], [2.0, 1.0], [3.0, 0.0]],
                    [[3.0, 0.0], [2.0, -1.0], [1.0, -1.0], [0.0, 0.0]]])  # fmt: skip
    lay = one(2, True, 1e-6, 3.0, 1e-9)
    follows, around = lay.neighbours(np.array([0]), np.array([1]))
    assert follows.tolist() == [True] and around.tolist() == [True]
    whole = _pairs(seg, 0, 0.0, 1.0, 1, 0.0, 1.0)
    assert _monotone(power(seg), whole, follows, around).tolist() == [False]
    # a piece of each near one joint is one arc round it
    near = _pairs(seg, 0, 0.7, 0.9, 1, 0.1, 0.3)
    assert _monotone(power(seg), near, follows, around).tolist() == [True]


def test_a_cusp_or_a_point_is_no_monotone_arc():
    # a zero tangent at the joint (a cusp turning back) and a segment that is one point
    cusp = np.array([[[0.0, 0.0], [1.0, 0.0], [2.0, 0.0], [2.0, 0.0]],
                     [[2.0, 0.0], [2.0, 0.0], [1.0, 0.5], [0.0, 0.5]]])  # fmt: skip
    point_ = np.array([[[0.0, 0.0], [1.0, 0.0], [2.0, 0.0], [3.0, 0.0]],
                       [[3.0, 0.0], [3.0, 0.0], [3.0, 0.0], [3.0, 0.0]]])  # fmt: skip
    lay = one(2, False, 1e-6, 3.0, 1e-9)
    follows, around = lay.neighbours(np.array([0]), np.array([1]))
    for seg in (cusp, point_):
        p = _pairs(seg, 0, 0.5, 1.0, 1, 0.0, 0.5)
        assert _monotone(power(seg), p, follows, around).tolist() == [False]


def test_pieces_on_one_line_whose_chords_overlap_are_lined():
    """By hand: two straight pieces on the x axis overlapping on [1, 2] are lined; moved
    apart along the axis (touching at a point, or apart) or off it by more than the slack
    they are not; a piece that bends away is not either."""
    eps = np.array([1e-9])

    def piece(x0, x1, y=0.0, bend=0.0):
        xs = np.linspace(x0, x1, 4)
        return np.array([[[xs[0], y], [xs[1], y + bend], [xs[2], y + bend], [xs[3], y]]])

    assert _lined(piece(0, 2), piece(3, 1), eps).tolist() == [True]  # either way round
    assert _lined(piece(0, 2), piece(2, 4), eps).tolist() == [False]  # a point in common
    assert _lined(piece(0, 2), piece(3, 4), eps).tolist() == [False]
    assert _lined(piece(0, 2), piece(1, 3, y=1e-6), eps).tolist() == [False]
    assert _lined(piece(0, 2), piece(1, 3, bend=1e-3), eps).tolist() == [False]
    assert _lined(piece(0, 2), piece(1, 3, y=1e-10), eps).tolist() == [True]  # within eps


def test_a_line_drawn_back_and_forth_with_uneven_turns_is_an_overlap(monkeypatch):
    """20 strokes along one line, each turning at a jittered point: the curve retraces
    itself (not simple, an overlap) and crosses nothing else, on the x axis or turned to
    3-4-5.  Its pieces speed up and slow down along the line, so their error bounds are
    not 0: halved to the tolerance they made 187,402 Newton starts (5 s for 21 points;
    81 took 74 s and 965 MB), lined at once a few hundred."""
    from spline import build
    from spline.analysis.crossings import subdivide
    from spline.report import report

    rng = np.random.default_rng(4)
    x = np.tile([0.0, 10.0], 11)[:21] + rng.uniform(-1, 1, 21)
    counted = []
    original = subdivide._round

    def counting(*args):
        pairs, found = original(*args)
        counted.append(len(found.i))
        return pairs, found

    monkeypatch.setattr(subdivide, "_round", counting)
    for points in (np.column_stack([x, 0 * x]), np.column_stack([0.6 * x, 0.8 * x])):
        r = report(build(points))
        assert (r.simple, r.overlap, len(r.self_intersections)) == (False, True, 0)
    assert sum(counted) < 5000
