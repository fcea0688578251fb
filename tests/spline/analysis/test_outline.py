"""The crossing search's polyline: the points of ``sample.flatten``, computed from rows."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import spline
from spline.analysis.crossings.outline import outline, turns_back
from spline.analysis.inflection import shape_of
from spline.sample import flatten


def flattened(segments, tol):
    """``sample.flatten`` with consecutive repeats dropped (what shapely must see)."""
    line = flatten(segments, tol)
    fresh = np.ones(len(line.points), dtype=bool)
    fresh[1:] = np.any(line.points[1:] != line.points[:-1], axis=1)
    return line.points[fresh], line.segment[fresh], line.s[fresh]


def curves():
    rng = np.random.default_rng(3)
    out = []
    for n, closed in ((3, False), (7, True), (40, True), (200, False), (2000, True)):
        theta = np.sort(rng.uniform(0, 2 * np.pi, n))
        r = 1 + 0.3 * rng.random(n)
        out.append((np.c_[r * np.cos(theta), r * np.sin(theta)] * 1e3 + 5e7, closed))
    out.append((rng.normal(size=(300, 2)), False))  # a scribble: many segments split
    return out


@pytest.mark.parametrize(("points", "closed"), curves())
@pytest.mark.parametrize("tol", [1e-1, 1e-3, 1e-6])
def test_outline_is_flatten_with_repeats_dropped(points, closed, tol):
    seg = spline.build(points, closed=closed).segments
    sh = shape_of(seg)
    scale = np.ptp(points) * tol
    got = outline(sh.x, sh.y, scale)
    want = flattened(seg, scale)
    for g, w in zip(got, want, strict=True):
        np.testing.assert_array_equal(g, w)


@settings(max_examples=40, deadline=None)
@given(
    st.lists(
        st.tuples(st.integers(-50, 50), st.integers(-50, 50)), min_size=2, max_size=30, unique=True
    ),
    st.sampled_from([1e-4, 1e-2, 1.0]),
    st.booleans(),
)
def test_outline_matches_flatten_on_random_polygons(points, tol, closed):
    if closed and len(points) < 3:
        closed = False
    seg = spline.build(points, closed=closed).segments
    sh = shape_of(seg)
    for g, w in zip(outline(sh.x, sh.y, tol), flattened(seg, tol), strict=True):
        np.testing.assert_array_equal(g, w)


def test_outline_refuses_too_many_points_as_flatten_does():
    seg = spline.build([[0, 0], [1, 1], [2, 0]]).segments
    sh = shape_of(seg)
    with pytest.raises(spline.SplineError, match="more than the limit"):
        outline(sh.x, sh.y, 1e-20)


@pytest.mark.parametrize(
    ("v", "closed", "back"),
    [
        ([[0, 0], [1, 0], [1, 1]], False, False),
        ([[0, 0], [2, 0], [1, 0]], False, True),  # runs back along itself
        ([[0, 0], [2, 0], [3, 0]], False, False),  # straight on
        ([[0, 0], [2, 0], [1, 1], [0, 0]], True, False),
        ([[1, 0], [2, 0], [0, 0], [1, 0]], True, True),  # closing edge turns back
    ],
)
def test_turns_back(v, closed, back):
    assert turns_back(np.array(v, dtype=float), closed) is back


def turned(v, closed):
    """Two consecutive edges antiparallel (within 1e-12), as written out (test reference)."""
    d = np.diff(v, axis=0)
    pairs = [(a, a + 1) for a in range(len(d) - 1)] + ([(len(d) - 1, 0)] if closed else [])
    for a, b in pairs:
        cross = d[a, 0] * d[b, 1] - d[a, 1] * d[b, 0]
        n = np.hypot(*d[a]) * np.hypot(*d[b])
        if abs(cross) <= 1e-12 * n and d[a] @ d[b] < 0:
            return True
    return False


@pytest.mark.parametrize(("block", "vertices"), [(1, 1 << 18), (2, 1 << 18), (5, 1 << 18),
                                                 (1000, 1), (1000, 7), (1000, 40)])  # fmt: skip
def test_a_set_in_blocks_is_each_curve_alone(monkeypatch, block, vertices):
    import spline.analysis.crossings.outline as module
    from spline.analysis.crossings.outline import outlines, turns_back_each

    rng = np.random.default_rng(5)
    sets = [spline.build(p, closed=c) for p, c in curves()[:4]]
    pts = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 0.0], [1.0, 0.0], [2.0, 1.0]])
    sets.append(spline.build(pts))  # repeated points: vertices repeated across segments
    sets.append(spline.build(rng.normal(size=(9, 2)), closed=True))
    seg = np.concatenate([c.segments for c in sets])
    offsets = np.cumsum([0] + [len(c.segments) for c in sets])
    sh = shape_of(seg)
    tol = np.concatenate([np.full(len(c.segments), 1e-3 * (i + 1)) for i, c in enumerate(sets)])
    monkeypatch.setattr(module, "_SEGMENTS", block)
    monkeypatch.setattr(module, "_VERTICES", vertices)  # blocks cut by vertex count as well
    monkeypatch.setattr(module, "_BLOCK", min(block, vertices) + 1)  # Bernstein sums, turn-backs
    line, at = outlines(sh.x, sh.y, tol, offsets)
    for i, c in enumerate(sets):  # sample.flatten's points, curve by curve
        points, segment, s = flattened(c.segments, 1e-3 * (i + 1))
        part = slice(at[i], at[i + 1])
        assert np.array_equal(line.points[part], points)
        assert np.array_equal(line.segment[part] - offsets[i], segment)
        assert np.array_equal(line.s[part], s)
    closed = np.array([c.closed for c in sets])
    each = turns_back_each(line.points, at, closed)
    for i in range(len(sets)):
        assert each[i] == turned(line.points[at[i] : at[i + 1]], bool(closed[i]))
    back = np.array([[0.0, 0.0], [2.0, 0.0], [1.0, 0.0], [5.0, 5.0], [6.0, 5.0], [7.0, 6.0]])
    for cut in (1, 2, 3):  # a turn-back on either side of a block's seam, and between curves
        monkeypatch.setattr(module, "_BLOCK", cut)
        assert turns_back_each(back, np.array([0, 3, 6]), np.array([False, False])).tolist() == [
            True, False]  # fmt: skip
    points_only, same = outlines(sh.x, sh.y, tol, offsets, where=False)
    assert np.array_equal(points_only.points, line.points) and np.array_equal(same, at)
    assert len(points_only.segment) == 0
