"""spline.analysis.bounds.bboxes: the boxes of a set are each curve's own box, bit for bit."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st


@settings(max_examples=40, deadline=None)
@given(st.lists(st.integers(2, 30), min_size=1, max_size=30), st.integers(0, 10**6))
def test_the_boxes_of_a_set_are_each_curves_box(sizes, seed):
    from spline import build_set
    from spline.analysis.bounds import bbox, bboxes

    rng = np.random.default_rng(seed)
    built = build_set([rng.normal(size=(n, 2)).cumsum(axis=0) for n in sizes])
    boxes = bboxes(built.segments, built.offsets)
    for box, c in zip(boxes, built.curves, strict=True):
        assert box.tobytes() == bbox(c.segments).tobytes()
