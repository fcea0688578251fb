"""Inflections and cusps, against hand values and dense sign-change counts."""

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

import spline
from spline.analysis.inflection import cusps, inflections, numerator, reversals, straight


def bernstein_derivatives(seg, s):
    """B'(s), B''(s) of one segment (4, 2) from the Bernstein form (independent of the code)."""
    p0, c1, c2, p1 = seg
    s = s[:, None]
    d1 = 3 * ((c1 - p0) * (1 - s) ** 2 + 2 * (c2 - c1) * (1 - s) * s + (p1 - c2) * s**2)
    d2 = 6 * ((c2 - 2 * c1 + p0) * (1 - s) + (p1 - 2 * c2 + c1) * s)
    return d1, d2


def dense_cross(seg, n=200_001):
    s = np.linspace(0.0, 1.0, n)
    d1, d2 = bernstein_derivatives(seg, s)
    return s, d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0]


def sign_changes(seg):
    s, c = dense_cross(seg)
    sign = np.sign(c[1:-1])  # ends may be exact zeros (tension 3)
    sign = sign[sign != 0]
    return int(np.count_nonzero(sign[1:] != sign[:-1]))


def bezier(seg, s):
    p0, c1, c2, p1 = seg
    s = np.asarray(s)[:, None]
    u = 1 - s
    return u**3 * p0 + 3 * u * u * s * c1 + 3 * u * s * s * c2 + s**3 * p1


ARCH = [[0.0, 0.0], [1.0, 1.0], [2.0, 0.0]]


def test_case_i_at_tension_4_has_two_inflections():
    c = spline.build(ARCH, tension=4.0)
    assert (c.case == 1).all()
    found = inflections(c.segments)
    for i, seg in enumerate(c.segments):
        assert sign_changes(seg) == 2
        assert np.count_nonzero(found.segment == i) == 2


def test_case_i_at_tension_2_5_has_none():
    c = spline.build(ARCH, tension=2.5)
    assert [sign_changes(seg) for seg in c.segments] == [0, 0]
    assert len(inflections(c.segments).segment) == 0


def test_inflection_points_are_zeros_of_the_cross_product():
    c = spline.build(ARCH, tension=4.0)
    found = inflections(c.segments)
    for i, s, p in zip(found.segment, found.s, found.point, strict=True):
        seg = c.segments[i]
        d1, d2 = bernstein_derivatives(seg, np.array([s]))
        cross = d1[0, 0] * d2[0, 1] - d1[0, 1] * d2[0, 0]
        scale = np.abs(d1).max() * np.abs(d2).max()
        assert abs(cross) <= 1e-12 * scale
        np.testing.assert_allclose(p, bezier(seg, [s])[0], atol=1e-14)


def test_s_curve_inflection_in_the_middle():
    # point symmetric about (1.5, 0): the inflection is the centre, s = 1/2
    seg = np.array([[[0, 0], [1, 1], [2, -1], [3, 0]]], dtype=float)
    found = inflections(seg)
    assert found.segment.tolist() == [0]
    np.testing.assert_allclose(found.s, [0.5], atol=1e-15)
    np.testing.assert_allclose(found.point, [[1.5, 0.0]], atol=1e-15)


def test_parabola_and_straight_segments_have_no_inflection():
    q0, q1, q2 = np.array([0.3, 0.1]), np.array([1.7, 2.9]), np.array([3.1, 0.2])
    parabola = np.array([[q0, q0 + 2 / 3 * (q1 - q0), q2 + 2 / 3 * (q1 - q2), q2]])
    line = np.array([[[0.1, 0.2], [0.4, 0.5], [1.3, 1.4], [2.2, 2.3]]])
    segs = np.concatenate([parabola, line])
    assert len(inflections(segs).segment) == 0
    assert straight(segs).tolist() == [False, True]
    # the cubic coefficients of the parabola vanish to rounding
    c = numerator(parabola)[0]
    assert abs(c[1]) + abs(c[2]) <= 1e-12 * abs(c[0])


def test_cusp_at_tension_6_on_a_square():
    # segment 0: m0 = 6 (0.5, -0.5), m1 = 6 (0.5, 0.5): [(0,0), (1,-1), (0,-1), (1,0)]
    square = [[0, 0], [1, 0], [1, 1], [0, 1]]
    c = spline.build(square, closed=True, tension=6.0)
    np.testing.assert_allclose(c.segments[0], [[0, 0], [1, -1], [0, -1], [1, 0]], atol=1e-15)
    found = cusps(c.segments)
    assert found.segment.tolist() == [0, 1, 2, 3]
    np.testing.assert_allclose(found.s, 0.5, atol=1e-12)
    np.testing.assert_allclose(found.point[0], [0.5, -0.75], atol=1e-12)
    assert len(inflections(c.segments).segment) == 0


def test_no_cusp_just_below_and_above_tension_6():
    square = [[0, 0], [1, 0], [1, 1], [0, 1]]
    for t in (5.9, 6.1):
        assert len(cusps(spline.build(square, closed=True, tension=t).segments).segment) == 0


def test_collinear_points_turning_back():
    # collinear: a0 = a1 = h/2, so c1 = p0 + t h / 6; along the line the speed is
    # 3.5 - 15 s + 15 s^2 at t = 7: zeros (15 -+ sqrt(15)) / 30
    c = spline.build([[0, 0], [1, 0], [2, 0]], tension=7.0)
    found = cusps(c.segments)
    root = np.array([15 - np.sqrt(15), 15 + np.sqrt(15)]) / 30
    assert found.segment.tolist() == [0, 0, 1, 1]
    np.testing.assert_allclose(found.s, np.tile(root, 2), atol=1e-12)
    assert reversals(c.segments).tolist() == [True, True]
    # t = 6: a double zero (the curve stops at the middle, then goes on)
    c6 = spline.build([[0, 0], [1, 0], [2, 0]], tension=6.0)
    stop = cusps(c6.segments)
    assert stop.segment.tolist() == [0, 1]
    np.testing.assert_allclose(stop.s, [0.5, 0.5], atol=1e-12)
    assert not reversals(c6.segments).any()
    assert not reversals(spline.build([[0, 0], [1, 0], [2, 0]]).segments).any()


def test_tension_zero_ends_are_no_cusps():
    c = spline.build([[0, 0], [1, 0], [1, 1], [0, 1]], closed=True, tension=0.0)
    assert len(cusps(c.segments).segment) == 0
    assert len(inflections(c.segments).segment) == 0


coordinate = st.floats(-10, 10, allow_nan=False)


@settings(max_examples=60, deadline=None)
@given(st.lists(st.tuples(coordinate, coordinate), min_size=4, max_size=4))
def test_inflection_count_matches_dense_sign_changes(ctrl):
    seg = np.array(ctrl, dtype=float)
    s, c = dense_cross(seg, 20_001)
    scale = np.abs(c).max()
    assume(scale > 1e-6)
    found = inflections(seg[None])
    roots = np.concatenate([[0.0], found.s, [1.0]])
    # keep away from near-double roots and roots near the ends, where a grid is blind
    assume(np.diff(roots).min() > 1e-3)
    assume(len(cusps(seg[None]).segment) == 0)
    assert len(found.s) == sign_changes(seg)
    # between consecutive roots the sign is constant and flips at each root
    mids = (roots[1:] + roots[:-1]) / 2
    d1, d2 = bernstein_derivatives(seg, mids)
    signs = np.sign(d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0])
    assert (signs[1:] != signs[:-1]).all()


@settings(max_examples=50, deadline=None)
@given(st.lists(st.tuples(coordinate, coordinate), min_size=3, max_size=8), st.floats(0.2, 8))
def test_cusp_points_have_zero_speed(points, t):
    pts = np.array(points)
    assume(np.all(np.hypot(*np.diff(pts, axis=0).T) > 1e-3))
    c = spline.build(pts, tension=t)
    found = cusps(c.segments)
    for i, s in zip(found.segment, found.s, strict=True):
        d1, _ = bernstein_derivatives(c.segments[i], np.array([s]))
        assert np.hypot(*d1[0]) <= 1e-8 * np.abs(np.diff(c.segments[i], axis=0)).max() * 3


@pytest.mark.parametrize("t", [2.0, 2.9, 3.0])
def test_circle_points_have_no_inflection_up_to_tension_3(t):
    theta = np.linspace(0, 2 * np.pi, 9)[:-1]
    c = spline.build(np.c_[np.cos(theta), np.sin(theta)], closed=True, tension=t)
    assert len(inflections(c.segments).segment) == 0


def test_many_random_segments_match_numpy_roots_of_the_cross_product():
    # vectorised over 20,000 segments, some near-tangent; reference: numpy's
    # roots of cross(B', B''), a quadratic fitted through 3 exact values, one by
    # one; segments with a root near 0 or 1 or a near-double root are left out
    rng = np.random.default_rng(11)
    seg = rng.normal(size=(20_000, 4, 2)) * 10.0 ** rng.integers(-6, 6, size=(20_000, 1, 1))
    seg[::4, 2] = seg[::4, 1] + 1e-7 * rng.normal(size=(5_000, 2))
    found = inflections(seg)
    got: dict[int, list[float]] = {}
    for i, s in zip(found.segment.tolist(), found.s.tolist(), strict=True):
        got.setdefault(i, []).append(s)
    s3 = np.array([0.0, 0.5, 1.0])
    compared = 0
    for i, one in enumerate(seg):
        d1, d2 = bernstein_derivatives(one, s3)
        cross = d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0]
        roots = np.polynomial.polynomial.polyroots(np.polynomial.polynomial.polyfit(s3, cross, 2))
        real = np.sort(roots[np.abs(roots.imag) == 0].real)
        if (
            np.any(np.abs(roots.imag) < 1e-6) and len(real) < len(roots)
            or np.any(np.abs(real) < 1e-6) or np.any(np.abs(real - 1) < 1e-6)
            or (len(real) == 2 and real[1] - real[0] < 1e-6)
        ):  # fmt: skip
            continue
        want = real[(real > 0) & (real < 1)]
        assert np.allclose(got.get(i, []), want, rtol=0, atol=1e-7), (i, got.get(i), want)
        compared += 1
    assert compared > 15_000 and len(found.s) > 5_000
