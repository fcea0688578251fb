"""spline.nesting against shapely's containment of the same polygons."""

from __future__ import annotations

import numpy as np
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st

from spline.nesting import nesting


def star(cx: float, cy: float, r: float, wobble: np.ndarray) -> np.ndarray:
    """A star-shaped ring around (cx, cy): simple, of radius r (1 +- wobble)."""
    a = np.linspace(0, 2 * np.pi, len(wobble), endpoint=False)
    rad = r * (1 + 0.3 * wobble)
    return np.column_stack([cx + rad * np.cos(a), cy + rad * np.sin(a)])


@settings(max_examples=60)
@given(
    st.lists(
        st.tuples(
            st.floats(-5, 5), st.floats(-5, 5), st.sampled_from([0.3, 1.0, 2.5, 6.0]),
            st.lists(st.floats(-1, 1), min_size=5, max_size=12),
        ),
        min_size=1, max_size=6,
    )
)  # fmt: skip
def test_depth_and_parent_are_shapelys_containment(rings):
    polys = [star(cx, cy, r, np.array(w)) for cx, cy, r, w in rings]
    shapes = [shapely.Polygon(p) for p in polys]
    # only sets of rings that do not cross: nesting is defined for valid shapes
    for i, a in enumerate(shapes):
        for b in shapes[i + 1 :]:
            if a.boundary.intersects(b.boundary):
                return
    depth, parent = nesting(polys)
    for a, pa in enumerate(shapes):
        around = [b for b, pb in enumerate(shapes) if b != a and pb.contains(pa)]
        assert depth[a] == len(around)
        if around:
            innermost = min(around, key=lambda b: shapes[b].area)
            assert parent[a] == innermost
        else:
            assert parent[a] == -1


def test_a_point_on_the_other_ring_counts_as_inside():
    square = np.array([[0, 0], [4, 0], [4, 4], [0, 4]], dtype=float)
    touching = np.array([[0, 2], [2, 1], [2, 3]], dtype=float)  # first point on the edge
    depth, parent = nesting([square, touching])
    assert depth.tolist() == [0, 1] and parent.tolist() == [-1, 0]
