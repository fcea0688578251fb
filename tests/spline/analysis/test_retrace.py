"""Segments traced again, found by sorting: against a plain reference written here."""

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from spline.analysis.crossings.retrace import duplicates


def reference(segments, curve):
    """Each segment against every earlier one of its curve, both ways round."""
    out = np.zeros(len(segments), dtype=bool)
    for a in range(len(segments)):
        if np.all(segments[a] == segments[a, 0]):
            continue  # a single point is not a retrace
        for b in range(a):
            if curve[a] == curve[b] and (
                np.array_equal(segments[a], segments[b])
                or np.array_equal(segments[a], segments[b, ::-1])
            ):
                out[a] = True
                break
    return out


@settings(max_examples=60, deadline=None)
@given(st.integers(1, 40), st.integers(0, 2**31), st.integers(1, 4))
def test_duplicates_are_the_plain_comparisons(k, seed, curves):
    rng = np.random.default_rng(seed)
    seg = rng.integers(-2, 3, size=(k, 4, 2)).astype(float)  # small integers: many repeats
    flip = rng.random(k) < 0.3
    seg[flip] = seg[flip, ::-1]
    seg[rng.random(k) < 0.1] = -0.0  # a point, and -0.0 against 0.0
    curve = np.sort(rng.integers(0, curves, k))
    assert np.array_equal(duplicates(seg, curve), reference(seg, curve))
    assert np.array_equal(duplicates(seg), reference(seg, np.zeros(k, dtype=int)))


def test_huge_coordinates_are_compared_exactly():
    seg = np.array([[[1e308, 0], [1e308, 1], [1e308, 2], [1e308, 3]],
                    [[1e308, 3], [1e308, 2], [1e308, 1], [1e308, 0]],
                    [[1e308, 0], [1e308, 1], [1e308, 2], [1e308, 4]]])  # fmt: skip
    assert duplicates(seg).tolist() == [False, True, False]
