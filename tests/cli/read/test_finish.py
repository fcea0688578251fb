"""The point counts of :mod:`cli.read.finish`, all curves at once, against a loop over points."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from cli.read.finish import _counted
from cli.read.model import Raw

_CURVE = st.tuples(
    st.lists(st.tuples(st.integers(0, 2), st.integers(0, 1)), max_size=7),
    st.sampled_from([None, True, False]),
)


def reference(points: list[tuple[int, int]], said: bool | None) -> tuple[bool, bool, int]:
    """Closed, ends where it starts, distinct points: one point at a time."""
    loops = len(points) >= 2 and points[-1] == points[0]
    closed = loops if said is None else said
    if closed and loops:
        points = points[:-1]
    runs = [q for i, q in enumerate(points) if i == 0 or q != points[i - 1]]
    if not runs:
        return closed, loops, 0
    if closed and len(set(runs)) <= 2:  # a ring of two points, back and forth: two
        return closed, loops, len(set(runs))
    if closed:  # after the first, the run heads that are not the first point
        return closed, loops, 1 + sum(q != runs[0] for q in runs[1:])
    return closed, loops, len(runs)


@settings(max_examples=400, deadline=None)
@given(st.lists(_CURVE, min_size=1, max_size=6), st.sampled_from([None, True, False]))
def test_counts_of_all_curves_at_once_are_each_curves(curves, forced) -> None:
    raws = [Raw(np.array(p, dtype=np.float64).reshape(-1, 2), "$", closed=c) for p, c in curves]
    want = [reference(p, forced if forced is not None else c) for p, c in curves]
    assert _counted(raws, forced) == want


def test_a_closed_square_with_its_closing_point_counts_four() -> None:
    square = np.array([[0, 0], [1, 0], [1, 1], [0, 1], [0, 0]], dtype=np.float64)
    assert _counted([Raw(square, "$"), Raw(square[:2], "$", closed=True)], None) == [
        (True, True, 4),
        (True, False, 2),
    ]
