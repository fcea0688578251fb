"""spline.apart.keep_apart: a set keeps its inputs' arrangement, checked with shapely.

Independent view: each curve sampled densely (300 points a segment) is a
shapely ring or line; after keep_apart, rings whose input polygons are apart
must be apart, and a curve's first point must be inside another curve exactly
when it is inside that curve's input polygon.
"""

from __future__ import annotations

import numpy as np
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st

from spline import build
from spline.apart import keep_apart
from spline.sample import per_segment

COAST = [[0, 0], [4, 0], [4, 1], [2, 1.2], [0, 1]]


def dense(curve) -> shapely.LinearRing:
    return shapely.LinearRing(per_segment(curve.segments, 300).points)


def star(cx: float, cy: float, r: float, n: int) -> np.ndarray:
    a = np.linspace(0, 2 * np.pi, n, endpoint=False)
    rad = r * (1 + 0.25 * np.cos(3 * a))
    return np.column_stack([cx + rad * np.cos(a), cy + rad * np.sin(a)])


@settings(max_examples=25, deadline=None)
@given(
    st.lists(
        st.tuples(st.floats(-0.3, 4.3), st.floats(-0.3, 1.5), st.floats(0.03, 0.15),
                  st.integers(3, 7)),
        min_size=1, max_size=5,
    )
)  # fmt: skip
def test_islands_apart_from_the_coast_stay_apart_and_inside_or_outside(islands):
    rings = [np.array(COAST, dtype=float)] + [star(*i) for i in islands]
    polygons = [shapely.Polygon(r) for r in rings]
    if not all(p.is_valid for p in polygons):
        return
    done = keep_apart(rings, closed=True)
    smooth = [dense(r.curve) for r in done]
    for a in range(len(rings)):
        for b in range(a + 1, len(rings)):
            if polygons[a].exterior.distance(polygons[b].exterior) > 1e-6:
                assert not smooth[a].intersects(smooth[b]), (a, b)
        for b in range(len(rings)):
            if a != b and polygons[a].exterior.distance(polygons[b].exterior) > 1e-6:
                probe = shapely.Point(rings[b][0])
                assert shapely.Polygon(smooth[a]).contains(probe) == polygons[a].contains(probe)


def test_points_never_involved_keep_their_tension_and_meeting_inputs_are_left_alone():
    island = [[1.6, 1.3], [2.4, 1.3], [2, 1.7]]
    far = [[10, 10], [11, 10], [10.5, 11]]
    done = keep_apart([COAST, island, far], closed=True)
    assert done[2].relaxed.tolist() == [] and done[2].tension.tolist() == [2.0, 2.0, 2.0]
    assert done[0].relaxed.tolist() == [2, 3, 4]  # the points of the bulge over the island
    assert (done[0].tension[[0, 1]] == 2.0).all()
    # an island that touches the coast in the input: its crossing stays
    touching = [[2, 1.2], [2.4, 1.4], [1.8, 1.6]]  # on the coast's vertex (2, 1.2)
    plain = [build(COAST, closed=True), build(touching, closed=True)]
    again = keep_apart([COAST, touching], closed=True)
    assert [r.curve.segments.tolist() for r in again] == [c.segments.tolist() for c in plain]


def test_a_swallowed_island_comes_out_again():
    # the smoothed corner at (4, 0.5) bulges to x = 4.59 and takes this islet in whole
    islet = [[4.2, 0.45], [4.3, 0.45], [4.25, 0.55]]
    plain = build(COAST, closed=True)
    assert shapely.Polygon(dense(plain)).contains(shapely.Polygon(islet))
    done = keep_apart([COAST, islet], closed=True)
    assert not shapely.Polygon(dense(done[0].curve)).intersects(
        shapely.Polygon(dense(done[1].curve))
    )
    assert done[0].relaxed.size > 0


def test_fixed_curves_are_obstacles_only():
    island = [[0.6, 1.35], [1.4, 1.35], [1.0, 1.75]]  # its curve clears the coast's polygon
    done = keep_apart([COAST, island], closed=True, fixed=[False, True])
    assert done[1].relaxed.tolist() == []
    assert not dense(done[0].curve).intersects(dense(done[1].curve))


def test_an_island_in_a_notch_is_not_swallowed_by_the_bulge_beside_it():
    """Keeping one island out straightens the segment nearest another (its ends go to
    tension 0), while the bulge of the next segment takes that other island in: the
    segment relaxed for it must be one with tension left (found by a newcomer's trial,
    an island 2.8 units from a six-point coast)."""
    coast = [[100.494, 44.743], [117.605, 64.654], [88.482, 58.787], [97.456, 77.243],
             [77.627, 72.896], [49.019, -54.441]]  # fmt: skip
    notch = [[96.843, 63.524], [96.381, 63.959], [96.012, 63.524], [96.381, 63.253]]
    near = [[112.818, 64.901], [110.569, 65.769], [110.631, 63.272]]
    rings = [np.array(r, dtype=float) for r in (coast, notch, near)]
    polygons = [shapely.Polygon(r) for r in rings]
    assert all(p.is_valid for p in polygons) and not polygons[0].intersects(polygons[1])
    done = keep_apart(rings, closed=True)
    smooth = [shapely.Polygon(dense(r.curve)) for r in done]
    for a in range(3):
        for b in range(3):
            if a != b:
                assert not smooth[a].boundary.intersects(smooth[b].boundary), (a, b)
                assert not smooth[a].contains(smooth[b]), (a, b)


def _coast_and_islands(seed: int) -> list[np.ndarray]:
    """A noisy coast with islands close to it and to each other, some far away."""
    rng = np.random.default_rng(seed)
    x = np.linspace(0, 20, 60)
    coast = np.column_stack([x, 1.0 + 0.3 * rng.normal(size=60)])
    coast = np.concatenate([coast, [[20, -3], [0, -3]]])
    rings = [coast]
    while len(rings) < 25:
        cx, r = rng.uniform(0.5, 19.5), rng.uniform(0.15, 0.4)
        cy = np.interp(cx, x, coast[:60, 1]) + 1.3 * r + rng.uniform(0.0, 0.2)
        if len(rings) >= 20:  # far away
            cx, cy = cx + 40, 30.0
        ring = star(cx, cy, r, int(rng.integers(3, 8)))
        if all(shapely.Polygon(ring).distance(shapely.Polygon(r)) > 1e-3 for r in rings):
            rings.append(ring)
    return rings


def test_rounds_that_search_only_about_the_changed_curves_are_whole_rounds(monkeypatch):
    import spline.apart as apart

    whole_met, whole_held = apart._met, apart._held
    for seed in (1, 2, 3):
        rings = _coast_and_islands(seed)
        fast = keep_apart(rings, closed=True)
        monkeypatch.setattr(apart, "_met", lambda c, t, d, b, s: whole_met(c, t, None, b, s))
        monkeypatch.setattr(apart, "_held", lambda c, t, p, d, b: whole_held(c, t, p, None, b))
        slow = keep_apart(rings, closed=True)
        monkeypatch.setattr(apart, "_met", whole_met)
        monkeypatch.setattr(apart, "_held", whole_held)
        assert sum(r.rounds for r in slow) > 3  # the set had rounds to do
        for a, b in zip(fast, slow, strict=True):
            assert a.rounds == b.rounds and np.array_equal(a.curve.segments, b.curve.segments)
