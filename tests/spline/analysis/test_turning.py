"""Whether a flattening turns back, from its stretches that can: the same answer as the
whole flattening, judged here edge pair by edge pair."""

import numpy as np
import pytest

import spline
from spline.analysis.crossings import turning
from spline.analysis.crossings.layout import layout, localised
from spline.analysis.crossings.outline import piece_counts
from spline.analysis.crossings.turning import monotone, turned
from spline.sample import flatten


def turns_back_whole(curve, tol):
    """Two consecutive edges of the whole flattening within ``tol`` run back over each other
    (opposite, and on one line within 1e-12): the definition, from flatten's points,
    relative to the curve's first point as the search's are."""
    p = flatten(curve.segments - curve.segments[0, 0], tol).points
    keep = np.ones(len(p), dtype=bool)
    keep[1:] = np.any(p[1:] != p[:-1], axis=1)
    p = p[keep]
    v = np.diff(p, axis=0)
    if curve.closed and len(v) >= 2:
        v = np.concatenate([v, v[:1]])
    a, b = v[:-1], v[1:]
    dot = np.einsum("qd,qd->q", a, b)
    cross = np.abs(a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0])
    return bool(np.any((dot < 0) & (cross <= 1e-12 * np.hypot(*a.T) * np.hypot(*b.T))))


def random_curve(rng, kind):
    n = int(rng.integers(2, 12))
    if kind == "line":  # back and forth along a line
        p = np.c_[rng.integers(0, 3, n), np.zeros(n)].astype(float)
    elif kind == "grid":  # repeats, reversals, collinear runs
        p = rng.integers(0, 3, (n, 2)).astype(float)
    elif kind == "walk":  # a random walk with a point repeated
        p = np.cumsum(rng.normal(size=(n, 2)), axis=0)
        p[rng.integers(0, n)] = p[rng.integers(0, n)]
    else:  # collinear, in any order, on a slanted line
        t = rng.uniform(0, 1, n)
        p = np.c_[t, 2 * t] + 10.0
    closed = bool(rng.integers(0, 2))
    tension = float(rng.choice([0.0, 0.5, 1.0, 2.0]))
    tangents = str(rng.choice(["catmull-rom", "chordal", "centripetal"]))
    try:
        return spline.build(p, closed=closed, tension=tension, tangents=tangents)
    except spline.SplineError:
        return None


@pytest.mark.parametrize("most", [1.0, 0.0])  # stretches always; the whole flattening
@pytest.mark.parametrize("seed", range(6))
def test_turned_is_the_whole_flattenings_answer_over_a_set(seed, most, monkeypatch):
    monkeypatch.setattr(turning, "_MOST", most)
    rng = np.random.default_rng(seed)
    curves = []
    while len(curves) < 120:
        c = random_curve(rng, ["line", "grid", "walk", "collinear"][len(curves) % 4])
        if c is not None:
            curves.append(c)
    seg = np.concatenate([c.segments for c in curves])
    sizes = [len(c.segments) for c in curves]
    offsets = np.concatenate([[0], np.cumsum(sizes)])
    extent = np.array([np.hypot(*np.ptp(c.segments.reshape(-1, 2), axis=0)) for c in curves])
    closed = np.array([c.closed for c in curves])
    lay = localised(layout(offsets, closed, 1e-6 * extent, extent, 1e-9), seg)
    origin = seg[lay.start, 0][lay.curve]
    x, y = seg[..., 0].T - origin[:, 0], seg[..., 1].T - origin[:, 1]
    ask = rng.random(len(curves)) < 0.7
    got = turned(x, y, lay, piece_counts(x, y, lay.own_tol), ask)
    want = []
    for c, curve in enumerate(curves):
        own = lay.own_tol[offsets[c] : offsets[c + 1]]
        # flatten takes one tolerance: the curves whose own are all their curve's
        want.append(turns_back_whole(curve, float(own.min())) if np.all(own == own[0]) else None)
    checked = [c for c in range(len(curves)) if want[c] is not None]
    assert len(checked) > 60
    assert not got[~ask].any()
    for c in checked:
        assert got[c] == (ask[c] and want[c]), (c, curves[c].points.tolist(), curves[c].closed)
    assert any(want[c] and ask[c] for c in checked)  # both answers are met
    assert any(not want[c] and ask[c] for c in checked)


def test_monotone_by_hand():
    # an arch; a stroke that runs back along itself; a corner (zero tangent at the start);
    # a point; a hodograph turning through half a turn exactly; an S within less than half
    # a turn; a hodograph turning through more than half a turn
    seg = np.array([
        [[0, 0], [1, 1], [2, 1], [3, 0]],
        [[0, 0], [2, 0], [2, 0], [1, 0]],
        [[0, 0], [0, 0], [1, 1], [2, 1]],
        [[1, 1], [1, 1], [1, 1], [1, 1]],
        [[0, 0], [1, 0], [1, 1], [0, 1]],
        [[0, 0], [1, 0], [1, 1], [2, 1]],
        [[0, 0], [1, 0], [0, 0.5], [-1, 0]],
    ], dtype=float)  # fmt: skip
    assert monotone(seg[..., 0].T, seg[..., 1].T).tolist() == [True, False, True, False, False,
                                                               True, False]  # fmt: skip


def whole_flattening_answer(x, y, lay, offsets, ask):
    """What the search asked before: turns_back_each of every asked curve's whole flattening
    within each segment's own tolerance (GPS stops included, which flatten's one tolerance
    cannot give)."""
    from spline.analysis.crossings.outline import outlines, turns_back_each

    line, at = outlines(x, y, lay.own_tol, offsets, where=False)
    return turns_back_each(line.points, at, lay.closed) & ask


def near_collinear(rng):
    """Points on one line up to their rounding, in any order: strokes that double back within
    1e-13 of straight, at joints and at a closed curve's seam."""
    n = int(rng.integers(3, 8))
    d = rng.normal(size=2)
    p = np.outer(rng.uniform(-2, 2, n), d) + rng.uniform(-500, 500, 2)
    closed = bool(rng.integers(0, 2))
    try:
        return spline.build(p, closed=closed, tension=float(rng.choice([0.0, 1.0, 2.0])),
                            tangents=str(rng.choice(["catmull-rom", "centripetal"])))  # fmt: skip
    except spline.SplineError:
        return None


def stopped_walk(rng):
    """A random walk with a GPS stop: a point repeated within 1e-9 to 1e-4 of a step."""
    p = np.cumsum(rng.normal(size=(int(rng.integers(4, 12)), 2)), axis=0)
    k = int(rng.integers(1, len(p) - 1))
    p = np.insert(p, k + 1, p[k] + rng.normal(0, 10.0 ** rng.uniform(-9, -4), 2), axis=0)
    return spline.build(p, closed=bool(rng.integers(0, 2)))


@pytest.mark.parametrize("seed", range(4))
def test_turned_is_the_whole_flattenings_answer_where_it_is_close(seed, monkeypatch):
    monkeypatch.setattr(turning, "_MOST", 1.0)  # the stretches, however many vertices
    rng = np.random.default_rng(100 + seed)
    curves = [spline.build([[-362.4449822295276, 341.5136282379377],
                            [-363.54183675642554, 339.31991918414184],
                            [-361.39538392933474, 343.61282483832343],
                            [-362.7340239024057, 340.93554489218155]],
                           tension=1.0, tangents="centripetal")]  # fmt: skip
    while len(curves) < 400:
        c = near_collinear(rng) if len(curves) % 2 else stopped_walk(rng)
        if c is not None:
            curves.append(c)
    seg = np.concatenate([c.segments for c in curves])
    offsets = np.concatenate([[0], np.cumsum([len(c.segments) for c in curves])])
    extent = np.array([np.hypot(*np.ptp(c.segments.reshape(-1, 2), axis=0)) for c in curves])
    closed = np.array([c.closed for c in curves])
    lay = localised(layout(offsets, closed, 1e-6 * extent, extent, 1e-9), seg)
    assert (lay.own_tol < lay.tol[lay.curve]).any()  # short segments: tolerances of their own
    origin = seg[lay.start, 0][lay.curve]
    x, y = seg[..., 0].T - origin[:, 0], seg[..., 1].T - origin[:, 1]
    ask = np.ones(len(curves), dtype=bool)
    ask[1::7] = False
    want = whole_flattening_answer(x, y, lay, offsets, ask)
    assert want[0]  # the stroke that doubles back within 1e-13 of straight
    got = turned(x, y, lay, piece_counts(x, y, lay.own_tol), ask)
    np.testing.assert_array_equal(got, want)
    assert want.sum() > 20 and (~want & ask).sum() > 20
