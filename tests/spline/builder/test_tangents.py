"""Tangent heuristics: the (leaving, arriving) pairs, by hand, open and closed."""

from __future__ import annotations

import math

import numpy as np
import pytest

import spline
from spline.builder.bias import ZERO
from spline.builder.tangents import HEURISTICS, base_pairs


def pairs(points: list, closed: bool, heuristic: str) -> np.ndarray:
    return base_pairs(np.array(points, dtype=float), closed, heuristic)


def test_heuristic_names() -> None:
    assert HEURISTICS == ("catmull-rom", "centripetal", "chordal", "bisector", "given")


def test_catmull_rom_closed_triangle() -> None:
    # T_i = (P_{i+1} - P_{i-1}) / 2: T_0 = ((4,0) - (4,3))/2 = (0, -1.5),
    # T_1 = ((4,3) - (0,0))/2 = (2, 1.5), T_2 = ((0,0) - (4,0))/2 = (-2, 0)
    got = pairs([[0, 0], [4, 0], [4, 3]], True, "catmull-rom")
    t0, t1, t2 = [0, -1.5], [2, 1.5], [-2, 0]
    np.testing.assert_allclose(got, [[t0, t1], [t1, t2], [t2, t0]])


def test_catmull_rom_open_parabola_ends() -> None:
    # T_1 = (P2 - P0)/2 = (2, 1.5); m_0 = 2(P1 - P0) - T_1 = (6, -1.5), which is
    # (-3 P0 + 4 P1 - P2)/2 = (16 - 4, -3)/2; m_2 = 2(P2 - P1) - T_1 = (-2, 4.5)
    got = pairs([[0, 0], [4, 0], [4, 3]], False, "catmull-rom")
    np.testing.assert_allclose(got, [[[6, -1.5], [2, 1.5]], [[2, 1.5], [-2, 4.5]]])
    p0, p1, p2 = np.array([[0, 0], [4, 0], [4, 3]], dtype=float)
    np.testing.assert_allclose(got[0, 0], (-3 * p0 + 4 * p1 - p2) / 2)


def test_end_tangent_is_that_of_the_parabola_through_the_end_points() -> None:
    # the uniform parabola q(u) through P0, P1, P2 at u = 0, 1, 2 has q'(0) = m_0
    p = np.array([[0.0, 0.0], [4.0, 0.0], [4.0, 3.0]])
    a = p[0]
    b = (-3 * p[0] + 4 * p[1] - p[2]) / 2  # q(u) = a + b u + c u^2
    c = (p[2] - 2 * p[1] + p[0]) / 2
    np.testing.assert_allclose([a + b + c, a + 2 * b + 4 * c], p[1:])
    np.testing.assert_allclose(pairs(p.tolist(), False, "catmull-rom")[0, 0], b)


@pytest.mark.parametrize("heuristic", ["catmull-rom", "centripetal", "chordal", "bisector"])
def test_two_points_open_use_the_chord(heuristic: str) -> None:
    np.testing.assert_allclose(pairs([[1, 1], [4, 5]], False, heuristic), [[[3, 4], [3, 4]]])


def test_chordal_open_by_hand() -> None:
    # (0,0), (4,0), (4,1): u_i = h_i = 4, 1.  At P1, g = d0/u0 - (d0 + d1)/(u0 + u1) + d1/u1
    # = (1, 0) - (4, 1)/5 + (0, 1) = (0.2, 0.8).  Segment 0 arrives with g u0 = (0.8, 3.2),
    # segment 1 leaves with g u1 = (0.2, 0.8); ends 2 d0 - (0.8, 3.2) = (7.2, -3.2) and
    # 2 d1 - (0.2, 0.8) = (-0.2, 1.2).
    got = pairs([[0, 0], [4, 0], [4, 1]], False, "chordal")
    np.testing.assert_allclose(got, [[[7.2, -3.2], [0.8, 3.2]], [[0.2, 0.8], [-0.2, 1.2]]])


def test_centripetal_open_by_hand() -> None:
    # u_i = sqrt(h_i) = 2, 1: g = (4, 0)/2 - (4, 1)/3 + (0, 1)/1 = (2/3, 2/3);
    # arriving g u0 = (4/3, 4/3), leaving g u1 = (2/3, 2/3);
    # ends (8, 0) - (4/3, 4/3) = (20/3, -4/3) and (0, 2) - (2/3, 2/3) = (-2/3, 4/3)
    got = pairs([[0, 0], [4, 0], [4, 1]], False, "centripetal")
    want = [[[20 / 3, -4 / 3], [4 / 3, 4 / 3]], [[2 / 3, 2 / 3], [-2 / 3, 4 / 3]]]
    np.testing.assert_allclose(got, want)


def test_chordal_closed_by_hand() -> None:
    # (0,0), (4,0), (4,3): d = (4,0), (0,3), (-4,-3), u = h = 4, 3, 5.
    # g_0 = (-4,-3)/5 - (0,-3)/9 + (4,0)/4 = (0.2, -4/15)
    # g_1 = (4,0)/4 - (4,3)/7 + (0,3)/3 = (3/7, 4/7)
    # g_2 = (0,3)/3 - (-4,0)/8 + (-4,-3)/5 = (-0.3, 0.4)
    # segment i: (g_i u_i, g_{i+1} u_i)
    g0, g1, g2 = np.array([0.2, -4 / 15]), np.array([3 / 7, 4 / 7]), np.array([-0.3, 0.4])
    want = [[4 * g0, 4 * g1], [3 * g1, 3 * g2], [5 * g2, 5 * g0]]
    np.testing.assert_allclose(pairs([[0, 0], [4, 0], [4, 3]], True, "chordal"), want)


def test_non_uniform_tangents_differ_between_neighbouring_segments() -> None:
    # the same global tangent, scaled by each segment's own knot interval
    got = pairs([[0, 0], [4, 0], [4, 1]], False, "chordal")
    np.testing.assert_allclose(got[0, 1] / 4, got[1, 0] / 1)


def test_bisector_closed_by_hand() -> None:
    # (0,0), (4,0), (4,3): at P1 the unit chords (1,0) + (0,1) = (1,1), mean length 3.5:
    # m_1 = 3.5 (1,1)/sqrt 2.  At P0: (-0.8,-0.6) + (1,0) = (0.2,-0.6), mean (5 + 4)/2.
    # At P2: (0,1) + (-0.8,-0.6) = (-0.8, 0.4), mean (3 + 5)/2.
    m0 = 4.5 * np.array([0.2, -0.6]) / math.hypot(0.2, -0.6)
    m1 = 3.5 * np.array([1, 1]) / math.sqrt(2)
    m2 = 4.0 * np.array([-0.8, 0.4]) / math.hypot(-0.8, 0.4)
    want = [[m0, m1], [m1, m2], [m2, m0]]
    np.testing.assert_allclose(pairs([[0, 0], [4, 0], [4, 3]], True, "bisector"), want)


def test_bisector_open_ends_and_exact_hairpin() -> None:
    # hairpin (0,0), (2,0), (1,0): unit chords (1,0) + (-1,0) = 0: zero tangent at P1;
    # the end rule then doubles the chords: m_0 = 2 (2, 0) - 0, m_2 = 2 (-1, 0) - 0
    got = pairs([[0, 0], [2, 0], [1, 0]], False, "bisector")
    np.testing.assert_allclose(got, [[[4, 0], [0, 0]], [[0, 0], [-2, 0]]])


def test_bisector_hairpin_off_axis_is_a_zero_tangent() -> None:
    # (0,0), (0.3,0.7), (-0.6,-1.4): the chords reverse exactly, so the unit sum is
    # zero; in floats it is ~1e-17 and gets the full mean length in its own direction
    got = pairs([[0, 0], [0.3, 0.7], [-0.6, -1.4]], False, "bisector")
    assert np.hypot(*got[0, 1]) < 1e-12 and np.hypot(*got[1, 0]) < 1e-12


def test_centripetal_hairpin_tangent_takes_the_chord_direction() -> None:
    # centripetal at a hairpin: d_in = a e, d_out = -b e gives
    # g = e (sqrt a - sqrt b - (a - b)/(sqrt a + sqrt b)) = 0 exactly, ~1e-16 in floats.
    # The engine classifies it ZERO (|m| <= EPS h) but keeps the noise's direction.
    p = [[0, 0], [0.3, 0.7], [-0.6, -1.4]]
    c = spline.build(p, tangents="centripetal")
    assert c.kind.tolist() == [ZERO, ZERO]
    np.testing.assert_allclose(c.directions[0, 1], np.array([0.3, 0.7]) / math.hypot(0.3, 0.7))
    np.testing.assert_allclose(c.directions[1, 0], np.array([-0.9, -2.1]) / math.hypot(0.9, 2.1))


def test_given_tangents_have_no_end_rule() -> None:
    m = [[1, 2], [3, -1], [0, 5]]
    open_ = spline.build([[0, 0], [4, 0], [4, 3]], tangents="given", given_tangents=m, bias="none")
    np.testing.assert_allclose(3 * (open_.segments[:, 1] - open_.segments[:, 0]), [[1, 2], [3, -1]])
    np.testing.assert_allclose(3 * (open_.segments[:, 3] - open_.segments[:, 2]), [[3, -1], [0, 5]])
    closed = spline.build(
        [[0, 0], [4, 0], [4, 3]], closed=True, tangents="given", given_tangents=m, bias="none"
    )
    np.testing.assert_allclose(3 * (closed.segments[2, 3] - closed.segments[2, 2]), [1, 2])


def test_given_tangents_follow_dropped_points() -> None:
    # tangents are given per input point; the repeat's tangent goes with it
    c = spline.build(
        [[0, 0], [0, 0], [4, 0]],
        tangents="given",
        given_tangents=[[1, 1], [9, 9], [1, -1]],
        bias="none",
    )
    np.testing.assert_allclose(3 * (c.segments[0, 1] - c.segments[0, 0]), [1, 1])


@pytest.mark.parametrize("heuristic", ["catmull-rom", "centripetal", "chordal", "bisector"])
def test_none_bias_tension_1_uses_the_heuristic_tangents(heuristic: str) -> None:
    p = [[0, 0], [4, 0], [5, 2], [3, 5], [-1, 3]]
    for closed in (False, True):
        m = pairs(p, closed, heuristic)
        c = spline.build(p, closed=closed, tangents=heuristic, bias="none")
        np.testing.assert_allclose(3 * (c.segments[:, 1] - c.segments[:, 0]), m[:, 0], atol=1e-13)
        np.testing.assert_allclose(3 * (c.segments[:, 3] - c.segments[:, 2]), m[:, 1], atol=1e-13)
