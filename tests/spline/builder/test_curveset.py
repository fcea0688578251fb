"""spline.build_set: a set's curves are, bit for bit, spline.build of each curve alone."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import spline
from spline import SplineError, build
from spline.builder.curveset import build_set

coordinate = st.floats(-100, 100, allow_nan=False).map(lambda v: round(v, 1))
curve = st.lists(st.tuples(coordinate, coordinate), min_size=2, max_size=12)


def same(a, b) -> None:
    assert a.closed == b.closed and a.dropped == b.dropped
    assert a.segments.tobytes() == b.segments.tobytes()  # bit for bit
    assert a.index.tolist() == b.index.tolist() and a.tension.tobytes() == b.tension.tobytes()
    assert a.quadratic.tolist() == b.quadratic.tolist() and a.case.tolist() == b.case.tolist()
    assert np.array_equal(a.apex, b.apex, equal_nan=True)
    assert a.drawing.scale.tobytes() == b.drawing.scale.tobytes() and a.bound == b.bound
    fields = [sorted(k for k in vars(c) if not k.startswith("_")) for c in (a, b)]
    assert type(a) is type(b) and fields[0] == fields[1]  # every field, of a set's curve too
    # the natural records: one solve of the whole set, each curve its rows
    assert a.directions.tobytes() == b.directions.tobytes() and a.kind.tolist() == b.kind.tolist()
    assert a.natural.tobytes() == b.natural.tobytes() and a.xy.tobytes() == b.xy.tobytes()
    for name in ("points", "start", "given"):
        x, y = getattr(a, name), getattr(b, name)
        assert (x is None and y is None) or x.tobytes() == y.tobytes(), name
    assert (a.mode, a.heuristic, a.ends) == (b.mode, b.heuristic, b.ends)


def alone(points, closed, **kwargs):
    try:
        return build(points, closed=closed, **kwargs)
    except SplineError:
        return None


@settings(max_examples=150, deadline=None)
@given(
    st.lists(st.tuples(curve, st.booleans()), min_size=1, max_size=8),
    st.sampled_from(["natural", "none"]),
    st.sampled_from([None, 0.0, 1.0, 2.0, 3.5]),
    st.sampled_from([2.0, None, 0.5]),
)
def test_each_curve_of_a_set_is_the_curve_alone(curves, bias, tension, bound):
    kwargs = {"bias": bias, "tension": tension, "bound": bound}
    points = [np.array(p, dtype=float) for p, _ in curves]
    closed = [c for _, c in curves]
    singles = [alone(p, c, **kwargs) for p, c in zip(points, closed, strict=True)]
    if any(s is None for s in singles):
        with pytest.raises(SplineError, match=r"^curve \d+: "):
            build_set(points, closed=closed, **kwargs)
        return
    got = build_set(points, closed=closed, **kwargs)
    assert len(got) == len(curves)
    for mine, theirs in zip(got.curves, singles, strict=True):
        same(mine, theirs)
    sizes = [len(s.segments) for s in singles]
    assert got.offsets.tolist() == np.concatenate([[0], np.cumsum(sizes)]).tolist()
    assert got.segments.tobytes() == np.concatenate([s.segments for s in singles]).tobytes()
    same_drawing(got, singles)
    assert got.dropping.tolist() == [bool(s.dropped) for s in singles]


def same_drawing(got, singles) -> None:
    """The set's drawing is its curves' drawings one after the other."""
    for name in ("case", "quadratic", "apex", "scale"):
        theirs = np.concatenate([getattr(s.drawing, name) for s in singles])
        assert getattr(got.drawing, name).tobytes() == theirs.tobytes(), name


@pytest.mark.parametrize("tangents", ["centripetal", "chordal", "bisector"])
def test_other_heuristics_and_paper_ends_build_curve_by_curve(tangents):
    rng = np.random.default_rng(4)
    points = [rng.normal(size=(9, 2)).cumsum(axis=0) for _ in range(5)]
    got = build_set(points, tangents=tangents, ends="paper")
    singles = [build(p, tangents=tangents, ends="paper") for p in points]
    for mine, theirs in zip(got.curves, singles, strict=True):
        same(mine, theirs)
    same_drawing(got, singles)
    assert got.dropping.tolist() == [bool(s.dropped) for s in singles]


def test_a_sets_curves_are_a_sequence_made_on_first_use():
    points = [[[0, 0], [1, 1], [2, 0]], [[5, 5], [6, 5], [6, 6]], [[0, 9], [3, 9]]]
    got = build_set(points)
    curves = got.curves
    assert len(curves) == 3 and curves[0] is curves[0]  # made once, then kept
    assert curves[-1] is curves[2] and curves[-3] is curves[0]
    assert curves[1:] == [curves[1], curves[2]] and curves[::-2] == [curves[2], curves[0]]
    assert list(curves) == [curves[0], curves[1], curves[2]]
    for j in (3, -4):
        with pytest.raises(IndexError):
            curves[j]
    with pytest.raises(TypeError):
        curves["1"]
    same(curves[-1], build(points[2]))
    assert curves.index(curves[1]) == 1 and curves[2] in curves


def test_ragged_points_with_offsets_and_per_curve_tension():
    a, b = [[0, 0], [1, 1], [2, 0]], [[5, 5], [6, 5], [6, 6]]
    flat = np.array(a + b, dtype=float)
    got = build_set(flat, [0, 3, 6], closed=[False, True], tension=[1.5, [1, 2, 3]])
    same(got.curves[0], build(a, tension=1.5))
    same(got.curves[1], build(b, closed=True, tension=[1, 2, 3]))
    with pytest.raises(SplineError, match="offsets"):
        build_set(flat, [0, 4, 5])


def test_a_million_points_in_many_curves_match_too():
    rng = np.random.default_rng(7)
    points = [rng.normal(size=(int(n), 2)).cumsum(axis=0) for n in rng.integers(2, 40, 3000)]
    closed = [bool(c) and len(p) >= 3 for p, c in zip(points, rng.integers(0, 2, 3000),
                                                        strict=True)]  # fmt: skip
    got = build_set(points, closed=closed)
    for j in range(0, 3000, 97):
        same(got.curves[j], build(points[j], closed=closed[j]))
    assert spline.build_set is build_set


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"tension": np.inf}, "`tension` must be finite"),
        ({"tension": -1.0}, "`tension` must be >= 0"),
        ({"bias_value": 5.0}, "`bias_value` must be in"),
        ({"given_tangents": [[[1.0, 0.0]] * 3] * 2}, "`given_tangents` needs tangents='given'"),
    ],
)
def test_what_build_refuses_the_set_refuses_naming_the_curve(kwargs, message):
    with pytest.raises(SplineError, match=r"^curve 0: " + message.replace("(", r"\(")):
        build_set([[[0, 0], [1, 1], [2, 0]]] * 2, **kwargs)
    with pytest.raises(SplineError, match="must be arrays of numbers"):
        build_set([[["a", "b"]]])
    with pytest.raises(SplineError, match="^`bound` must be"):  # one for the set: no curve
        build_set([[[0, 0], [1, 1], [2, 0]]] * 2, bound=-2.0)


def test_dropping_says_which_curves_dropped_points():
    """By hand: a repeat, a closing duplicate, and a curve with neither."""
    points = [[[0, 0], [0, 0], [1, 1]], [[0, 0], [1, 0], [1, 1], [0, 0]], [[0, 0], [1, 0]]]
    got = build_set(points, closed=[False, True, False])
    assert got.dropping.tolist() == [True, True, False]
    assert [c.dropped for c in got.curves] == [(1,), (3,), ()]
    by_one = build_set(points, closed=[False, True, False], tangents="chordal")  # one by one
    assert by_one.dropping.tolist() == [True, True, False]
