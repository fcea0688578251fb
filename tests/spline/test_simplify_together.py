"""spline.simplify.together.simplified_apart: simplified curves of a set keep their inputs'
arrangement, and every input point stays within the tolerance.

Independent view: each curve sampled densely (300 points a segment) is a shapely
line or ring; two curves whose inputs are farther apart than 1e-6 must not meet,
a curve's first point lies inside another curve exactly when it lies inside that
curve's input polygon, and every input point lies within the tolerance of its
curve's sampling (plus the sampling's own error, bounded by the chord's sagitta,
far below the tolerances here).
"""

from __future__ import annotations

import numpy as np
import pytest
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st

from spline.report import between
from spline.sample import per_segment
from spline.simplify import simplify
from spline.simplify.together import simplified_apart


def dense(curve):
    points = per_segment(curve.segments, 300).points
    return shapely.LinearRing(points) if curve.closed else shapely.LineString(points)


def within_tolerance(points, curve, tol) -> bool:
    line = dense(curve)
    far = max(line.distance(shapely.Point(p)) for p in np.asarray(points, dtype=float))
    return far <= tol * (1 + 1e-3)


def arranged(inputs, closed, curves) -> None:
    lines = [shapely.LinearRing(p) if c else shapely.LineString(p)
             for p, c in zip(inputs, closed, strict=True)]  # fmt: skip
    smooth = [dense(c) for c in curves]
    for a in range(len(inputs)):
        for b in range(len(inputs)):
            if a == b or lines[a].distance(lines[b]) <= 1e-6:
                continue
            assert not smooth[a].intersects(smooth[b]), (a, b)
            if closed[a]:
                probe = shapely.Point(inputs[b][0])
                inside = shapely.Polygon(smooth[a]).contains(probe)
                assert inside == shapely.Polygon(lines[a]).contains(probe), (a, b)


def zigzags() -> list[np.ndarray]:
    one = np.array([[i, i % 2] for i in range(8)], dtype=float)
    return [one, one + [0.5, 0.6]]


def test_zigzags_that_cross_once_simplified_are_kept_apart():
    inputs, tol = zigzags(), 0.01
    alone = [simplify(p, tol, keep_simple=True) for p in inputs]
    assert between([s.curve for s in alone])  # the case: simplified alone, they cross
    done = simplified_apart(inputs, alone, closed=[False, False])
    assert between([s.curve for s in done]) == []
    arranged(inputs, [False, False], [s.curve for s in done])
    for p, s in zip(inputs, done, strict=True):
        assert s.max_deviation <= tol and within_tolerance(p, s.curve, tol)
        assert s.kept[0] == 0 and s.kept[-1] == len(p) - 1
        assert s.relaxed.tension.shape == (len(p),)


@pytest.mark.parametrize("how", ["smoothing", "cutting"])
def test_an_island_the_coast_would_take_in_stays_out(how):
    """``smoothing``: a hexagon keeps its six points, and its curve bulges over an island
    off one of its sides.  ``cutting``: Douglas-Peucker cuts across a bay shallower than
    the tolerance, and the kept ring takes in the island in the bay."""
    if how == "smoothing":
        a = np.pi / 3 * np.arange(6)
        coast, tol = np.column_stack([10 * np.cos(a), 10 * np.sin(a)]), 0.01
        c = 9.3 * np.array([np.cos(np.pi / 6), np.sin(np.pi / 6)])
    else:  # a square with points 1 apart, and a bay 0.3 deep in its bottom side
        t = np.arange(20.0)
        coast = np.concatenate([np.c_[t, 0 * t], np.c_[20 + 0 * t, t], np.c_[20 - t, 20 + 0 * t],
                                np.c_[0 * t, 20 - t]])  # fmt: skip
        coast[4:7, 1] = 0.3
        coast, tol, c = coast, 0.5, np.array([4.97, 0.1])
    island = c + 0.05 * np.array([[0, 0], [1, 0], [0.5, 0.8]])
    inputs = [coast, island]
    assert not shapely.Polygon(coast).intersects(shapely.Polygon(island))
    alone = [simplify(p, tol, closed=True, keep_simple=True) for p in inputs]
    swallowed = shapely.Polygon(dense(alone[0].curve)).contains(shapely.Point(island[0]))
    assert swallowed  # the case: simplified alone, the coast takes the island in
    kept = shapely.Polygon(coast[alone[0].kept]).contains(shapely.Point(island[0]))
    assert kept == (how == "cutting")  # there, the kept points' ring itself takes it in
    done = simplified_apart(inputs, alone, closed=[True, True])
    arranged(inputs, [True, True], [s.curve for s in done])
    for p, s in zip(inputs, done, strict=True):
        assert s.max_deviation <= tol and within_tolerance(p, s.curve, tol)


def test_a_set_with_nothing_to_do_comes_back_as_it_came():
    far = [np.array([[0, 0], [1, 0.2], [2, 0], [3, 0.3]]), np.array([[0, 9], [1, 9.2], [2, 9]])]
    alone = [simplify(p, 0.05, keep_simple=True) for p in far]
    done = simplified_apart(far, alone, closed=[False, False])
    assert all(d is s for d, s in zip(done, alone, strict=True))


@settings(max_examples=30, deadline=None)
@given(st.integers(0, 10_000), st.integers(2, 4), st.sampled_from([0.05, 0.1, 0.3]))
def test_noisy_neighbours_keep_apart_within_the_tolerance(seed, count, tol):
    """Wavy lines 0.1 apart with noise of up to 0.045, simplified at tolerances beyond the
    gap: simplified alone, about one set in five crosses where the inputs do not."""
    rng = np.random.default_rng(seed)
    x = np.linspace(0, 10, 80)
    inputs = [np.column_stack([x, 0.1 * k + rng.uniform(-0.045, 0.045, len(x)) + 0.5 * np.sin(x)])
              for k in range(count)]  # fmt: skip
    alone = [simplify(p, tol, keep_simple=True) for p in inputs]
    done = simplified_apart(inputs, alone, closed=[False] * count)
    arranged(inputs, [False] * count, [s.curve for s in done])
    for p, s in zip(inputs, done, strict=True):
        assert s.max_deviation <= tol and within_tolerance(p, s.curve, tol)
        assert (np.diff(s.kept) > 0).all() and s.kept[0] == 0 and s.kept[-1] == len(p) - 1


def test_the_noisy_neighbours_do_cross_when_simplified_alone():
    """The property above tests something: among its sets, simplified alone, some cross."""
    crossing = 0
    for seed in range(12):
        rng = np.random.default_rng(seed)
        x = np.linspace(0, 10, 80)
        inputs = [np.column_stack([x, 0.1 * k + rng.uniform(-0.045, 0.045, len(x))
                                   + 0.5 * np.sin(x)]) for k in range(3)]  # fmt: skip
        alone = [simplify(p, 0.1, keep_simple=True) for p in inputs]
        crossing += bool(between([s.curve for s in alone]))
    assert crossing >= 2


def test_one_entry_per_curve():
    from spline import SplineError

    inputs = zigzags()
    alone = [simplify(p, 0.01) for p in inputs]
    with pytest.raises(SplineError, match="one entry per curve"):
        simplified_apart(inputs, alone[:1], closed=[False, False])


def test_a_set_of_none_or_one_is_as_it_came():
    one = simplify(zigzags()[0], 0.01)
    assert simplified_apart([], [], closed=[]) == []
    (same,) = simplified_apart([zigzags()[0]], [one], closed=[False])
    assert same is one
