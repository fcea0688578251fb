"""Every claim of the paper (Fletcher and McAllister), verified.

Each claim is checked twice: exactly, in ``fractions.Fraction`` arithmetic, on
the independent reference (``paper_reference``), and in floats on the engine
(``spline.build``).  Polynomials are formed here from the Bezier control
points, not with ``spline.bezier``.  The findings are summarised for the lead
in the report; the test names below are the ones it cites.
"""

from __future__ import annotations

import math
from fractions import Fraction

import numpy as np
import paper_reference as R
import shapely
from hypothesis import assume, example, given, settings
from hypothesis import strategies as st

import spline

F = Fraction


def paper_build(*args: object, **kwargs: object) -> spline.Curve:
    """``spline.build`` with the paper's unbounded natural bias (``bound=None``)."""
    return spline.build(*args, bound=None, **kwargs)  # type: ignore[arg-type]


R2 = math.sqrt(2)
coord = st.integers(-20, 20)
grid_point = st.tuples(coord, coord)
positive = st.fractions(min_value=F(1, 8), max_value=8, max_denominator=8)


def tension_between(lo: Fraction, hi: Fraction) -> st.SearchStrategy[Fraction]:
    """Rational tensions strictly inside ``(lo, hi)``."""
    return st.fractions(min_value=lo, max_value=hi, max_denominator=64).filter(
        lambda t: lo < t < hi
    )


# --- exact polynomial helpers (independent of spline.bezier) -------------------


def power_basis(seg: R.Segment) -> list[R.Vec]:
    """``a0..a3`` of ``B(s) = sum a_j s^j`` from the control points ``b0..b3``."""
    b0, b1, b2, b3 = seg
    a1 = R.mul(3, R.sub(b1, b0))
    a2 = R.mul(3, R.add(R.sub(b0, R.mul(2, b1)), b2))
    a3 = R.add(R.sub(R.mul(3, b1), b0), R.sub(b3, R.mul(3, b2)))
    return [b0, a1, a2, a3]


def inflection_polynomial(seg: R.Segment) -> tuple[R.Num, R.Num, R.Num]:
    """``cross(B', B'') = q0 + q1 s + q2 s^2`` (the cubic term cancels).

    With ``B' = a1 + 2 a2 s + 3 a3 s^2`` and ``B'' = 2 a2 + 6 a3 s``:
    ``q0 = 2 a1 x a2``, ``q1 = 6 a1 x a3``, ``q2 = 12 a2 x a3 + 6 a3 x a2 = 6 a2 x a3``.
    """
    _, a1, a2, a3 = power_basis(seg)
    return 2 * R.cross(a1, a2), 6 * R.cross(a1, a3), 6 * R.cross(a2, a3)


def _sign(v: R.Num) -> int:
    return (v > 0) - (v < 0)


def _sign_sqrt(p: Fraction, q: Fraction, disc: Fraction) -> int:
    """Exact sign of ``p + q sqrt(disc)``, ``disc > 0``."""
    if _sign(p) * _sign(q) >= 0:
        return _sign(p) or _sign(q)
    return _sign(p) * _sign(p * p - q * q * disc)


def sign_changes_in_open_unit(q0: Fraction, q1: Fraction, q2: Fraction) -> int:
    """Roots of odd multiplicity of ``q0 + q1 s + q2 s^2`` in (0, 1), exactly."""
    if q2 == 0:
        return int(q1 != 0 and 0 < -q0 / q1 < 1)
    disc = q1 * q1 - 4 * q2 * q0
    if disc <= 0:
        return 0  # no real root, or a double root (no sign change)
    count = 0
    for branch in (1, -1):
        # root r = (-q1 + branch sqrt(disc)) / (2 q2)
        above_0 = _sign_sqrt(-q1, F(branch), disc) * _sign(q2) > 0
        below_1 = _sign_sqrt(-q1 - 2 * q2, F(branch), disc) * _sign(q2) < 0
        count += above_0 and below_1
    return count


def poly_at(coeffs: list[R.Vec], s: Fraction) -> R.Vec:
    x = sum(c[0] * s**j for j, c in enumerate(coeffs))
    y = sum(c[1] * s**j for j, c in enumerate(coeffs))
    return (x, y)


def derivative_at(seg: R.Segment, s: Fraction) -> R.Vec:
    _, a1, a2, a3 = power_basis(seg)
    return R.add(R.add(a1, R.mul(2 * s, a2)), R.mul(3 * s * s, a3))


def second_derivative_at(seg: R.Segment, s: Fraction) -> R.Vec:
    _, _, a2, a3 = power_basis(seg)
    return R.add(R.mul(2, a2), R.mul(6 * s, a3))


# --- float helpers on engine output ---------------------------------------------


def bernstein(seg: np.ndarray, s: np.ndarray) -> np.ndarray:
    """Points ``(k, m, 2)`` of Bezier segments ``(k, 4, 2)`` at ``s`` ``(m,)``."""
    u = 1.0 - s
    w = np.stack([u**3, 3 * u * u * s, 3 * u * s * s, s**3], axis=1)
    return np.einsum("mj,kjd->kmd", w, seg)


def bernstein_derivative(seg: np.ndarray, s: np.ndarray) -> np.ndarray:
    u = 1.0 - s
    w = np.stack([u * u, 2 * u * s, s * s], axis=1)
    return 3.0 * np.einsum("mj,kjd->kmd", w, np.diff(seg, axis=1))


def engine_segment(p0: R.Vec, p1: R.Vec, m0: R.Vec, m1: R.Vec, t: R.Num) -> spline.Curve:
    """One segment built by the engine from given tangents."""
    pts = [[float(v) for v in p0], [float(v) for v in p1]]
    tan = [[float(v) for v in m0], [float(v) for v in m1]]
    return paper_build(pts, tangents="given", given_tangents=tan, tension=float(t))


def reference_segment(p0: R.Vec, p1: R.Vec, m0: R.Vec, m1: R.Vec, t: R.Num) -> R.Segment:
    segs, _ = R.natural_segments([p0, p1], tension=t, tangents=[m0, m1], bound=None)
    return segs[0]


def as_fractions(seg: np.ndarray) -> R.Segment:
    """An engine segment ``(4, 2)`` as exact fractions of its floats."""
    return tuple((F(float(q[0])), F(float(q[1]))) for q in seg)  # type: ignore[return-value]


@st.composite
def case_i_segments(draw: st.DrawFn) -> tuple[R.Vec, R.Vec, R.Vec, R.Vec, R.Vec]:
    """``(p0, p1, m0, m1, apex)``: a non-degenerate triangle, tangents of any length."""
    p0, p1, apex = (R.fractions([draw(grid_point)])[0] for _ in range(3))
    assume(R.cross(R.sub(apex, p0), R.sub(p1, p0)) != 0)
    m0 = R.mul(draw(positive), R.sub(apex, p0))
    m1 = R.mul(draw(positive), R.sub(p1, apex))
    return p0, p1, m0, m1, apex


@st.composite
def s_segments(draw: st.DrawFn) -> tuple[R.Vec, R.Vec, R.Vec, R.Vec, R.Vec]:
    """``(p0, p1, m0, m1, apex')``: a case ii / iii segment and its reflected apex.

    Every case ii / iii segment with a positive reflected solve is of this form:
    ``m0`` is the mirror image of ``apex' - p0``, ``m1`` is along ``p1 - apex'``.
    """
    p0, p1, apex = (R.fractions([draw(grid_point)])[0] for _ in range(3))
    d = R.sub(p1, p0)
    assume(R.cross(R.sub(apex, p0), d) != 0)
    m0 = R.mul(draw(positive), R.mirror(R.sub(apex, p0), d))
    m1 = R.mul(draw(positive), R.sub(p1, apex))
    # the two tangents along one line through the chord would be degenerate
    assume(R.cross(m0, d) != 0 and R.cross(m1, d) != 0)
    return p0, p1, m0, m1, apex


# --- equation (2): the Hermite basis, corrected --------------------------------


def test_hermite_basis_is_the_bezier_of_the_hermite_data() -> None:
    # H(s) = [1 - 3s^2 + 2s^3, 3s^2 - 2s^3, s - 2s^2 + s^3, -s^2 + s^3] (OCR fixed)
    p0, p1, m0, m1 = (F(1), F(-2)), (F(5), F(3)), (F(7), F(1)), (F(-2), F(4))
    seg = R.hermite_to_bezier(p0, p1, m0, m1)
    c = paper_build([p0, p1], tangents="given", given_tangents=[m0, m1], bias="none")
    np.testing.assert_allclose(c.segments[0], np.array(R.as_floats([seg])[0]), rtol=1e-15)
    for s in (F(0), F(1, 7), F(1, 2), F(5, 6), F(1)):
        h = (1 - 3 * s**2 + 2 * s**3, 3 * s**2 - 2 * s**3, s - 2 * s**2 + s**3, -(s**2) + s**3)
        v = R.add(R.add(R.mul(h[0], p0), R.mul(h[1], p1)), R.add(R.mul(h[2], m0), R.mul(h[3], m1)))
        assert poly_at(power_basis(seg), s) == v
    assert derivative_at(seg, F(0)) == m0 and derivative_at(seg, F(1)) == m1


# --- case i -----------------------------------------------------------------------


@settings(max_examples=40, deadline=None)
@given(case_i_segments())
def test_case_i_rescaled_tangents_meet_at_the_apex(data: tuple) -> None:
    p0, p1, m0, m1, apex = data
    nat = R.natural_pair(R.sub(p1, p0), m0, m1)
    assert nat.case == R.CASE_I
    assert R.add(p0, nat.m0) == apex and R.sub(p1, nat.m1) == apex
    c = engine_segment(p0, p1, m0, m1, 2)
    assert c.case[0] == 1
    np.testing.assert_allclose(c.apex[0], [float(apex[0]), float(apex[1])], atol=1e-12 * 40)


@settings(max_examples=40, deadline=None)
@given(case_i_segments(), tension_between(F(0), F(8)))
def test_case_i_tension_2_is_a_parametric_quadratic(data: tuple, t: Fraction) -> None:
    p0, p1, m0, m1, apex = data
    a3 = power_basis(reference_segment(p0, p1, m0, m1, 2))[3]
    assert a3 == (0, 0)
    a3_other = power_basis(reference_segment(p0, p1, m0, m1, t))[3]
    assert (a3_other == (0, 0)) == (t == 2)
    c = engine_segment(p0, p1, m0, m1, 2)
    seg = c.segments[0]
    a3_engine = -seg[0] + 3 * seg[1] - 3 * seg[2] + seg[3]
    assert np.abs(a3_engine).max() <= 1e-12 * np.abs(seg).max()
    assert c.quadratic.tolist() == [True]


@settings(max_examples=40, deadline=None)
@given(case_i_segments())
def test_case_i_tension_3_zero_curvature_at_both_ends(data: tuple) -> None:
    p0, p1, m0, m1, _ = data
    seg = reference_segment(p0, p1, m0, m1, 3)
    for s in (F(0), F(1)):
        assert R.cross(derivative_at(seg, s), second_derivative_at(seg, s)) == 0
    # and not at tension 2, so the check can fail
    seg2 = reference_segment(p0, p1, m0, m1, 2)
    assert R.cross(derivative_at(seg2, F(0)), second_derivative_at(seg2, F(0))) != 0
    e = engine_segment(p0, p1, m0, m1, 3).segments
    d1 = bernstein_derivative(e, np.array([0.0, 1.0]))[0]
    d2 = np.array([6 * (e[0, 0] - 2 * e[0, 1] + e[0, 2]), 6 * (e[0, 1] - 2 * e[0, 2] + e[0, 3])])
    cross = d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0]
    scale = np.hypot(*d1.T) * np.hypot(*d2.T)
    assert (np.abs(cross) <= 1e-12 * scale).all()


@settings(max_examples=40, deadline=None)
@given(case_i_segments(), tension_between(F(0), F(3)))
def test_case_i_no_inflection_below_tension_3(data: tuple, t: Fraction) -> None:
    p0, p1, m0, m1, _ = data
    assert (
        sign_changes_in_open_unit(*inflection_polynomial(reference_segment(p0, p1, m0, m1, t))) == 0
    )
    e = engine_segment(p0, p1, m0, m1, t).segments[0]
    assert sign_changes_in_open_unit(*inflection_polynomial(as_fractions(e))) == 0


@settings(max_examples=40, deadline=None)
@given(case_i_segments(), tension_between(F(3), F(6)))
def test_case_i_two_inflections_between_tension_3_and_6(data: tuple, t: Fraction) -> None:
    p0, p1, m0, m1, _ = data
    seg = reference_segment(p0, p1, m0, m1, t)
    assert sign_changes_in_open_unit(*inflection_polynomial(seg)) == 2
    if F(301, 100) < t < F(599, 100):  # float roots well inside (0, 1)
        e = engine_segment(p0, p1, m0, m1, t).segments[0]
        assert sign_changes_in_open_unit(*inflection_polynomial(as_fractions(e))) == 2


@settings(max_examples=40, deadline=None)
@given(case_i_segments(), tension_between(F(0), F(40)))
def test_case_i_inflections_do_not_depend_on_the_triangle(data: tuple, t: Fraction) -> None:
    # With tau = t/3, by hand in the frame u = apex - p0, v = p1 - apex:
    # cross(B', B'') = 18 tau cross(u, v) [(1 - tau) - (2 - 3 tau) s + (2 - 3 tau) s^2],
    # inflections at s = 1/2 +- sqrt((6 - t) / (12 (t - 2))), for 3 < t < 6 only.
    p0, p1, m0, m1, apex = data
    q0, q1, q2 = inflection_polynomial(reference_segment(p0, p1, m0, m1, t))
    tau = t / 3
    k = 18 * tau * R.cross(R.sub(apex, p0), R.sub(p1, apex))
    assert (q0, q1, q2) == (k * (1 - tau), -k * (2 - 3 * tau), k * (2 - 3 * tau))


@settings(max_examples=40, deadline=None)
@given(case_i_segments(), st.floats(6.05, 50.0))
def test_case_i_above_tension_6_no_inflection_but_a_loop(data: tuple, t: float) -> None:
    p0, p1, m0, m1, _ = data
    tf = F(t)
    assert (
        sign_changes_in_open_unit(*inflection_polynomial(reference_segment(p0, p1, m0, m1, tf)))
        == 0
    )
    e = engine_segment(p0, p1, m0, m1, t).segments
    assert not shapely.LineString(bernstein(e, np.linspace(0, 1, 2001))[0]).is_simple
    below = engine_segment(p0, p1, m0, m1, 5.9).segments
    assert shapely.LineString(bernstein(below, np.linspace(0, 1, 2001))[0]).is_simple


@settings(max_examples=40, deadline=None)
@given(case_i_segments())
def test_case_i_tension_6_cusp_at_half(data: tuple) -> None:
    p0, p1, m0, m1, _ = data
    seg = reference_segment(p0, p1, m0, m1, 6)
    assert derivative_at(seg, F(1, 2)) == (0, 0)
    assert sign_changes_in_open_unit(*inflection_polynomial(seg)) == 0  # a cusp, not inflections
    # the speed vanishes only there: |B'|^2 is a quartic with a double root at 1/2
    for s in (F(0), F(1, 4), F(49, 100), F(51, 100), F(1)):
        assert derivative_at(seg, s) != (0, 0)
    e = engine_segment(p0, p1, m0, m1, 6).segments
    speed = np.hypot(*bernstein_derivative(e, np.array([0.5]))[0, 0])
    assert speed <= 1e-12 * np.abs(e).max()


# --- cases ii and iii -----------------------------------------------------------------


@settings(max_examples=80, deadline=None)
@given(st.tuples(coord, coord), st.tuples(coord, coord), st.tuples(coord, coord))
def test_reflected_solve_gives_positive_product_when_solvable(c: tuple, a: tuple, b: tuple) -> None:
    d, m0, m1 = R.fractions([c, a, b])
    assume(R.cross(m0, m1) != 0 and R.cross(m0, d) != 0 and R.cross(m1, d) != 0)
    det = R.cross(m0, m1)
    x, y = R.cross(d, m1) / det, R.cross(m0, d) / det
    assume(x * y < 0)  # case ii or iii
    r = R.mirror(m0, d)
    det_r = R.cross(r, m1)
    if det_r != 0:
        xr, yr = R.cross(d, m1) / det_r, R.cross(r, d) / det_r
        assert xr * yr > 0


def test_reflected_solve_can_put_the_apex_behind() -> None:
    # x(-1, 1) + y(-2, 1) = (1, 0): x = 1, y = -1 (case ii); mirrored:
    # x'(-1, -1) + y'(-2, 1) = (1, 0): x' = y' = -1/3 < 0.  The paper would flip
    # both tangents; the specification makes it degenerate (|C|/2 each).
    p0, p1, m0, m1 = (F(0), F(0)), (F(1), F(0)), (F(-1), F(1)), (F(-2), F(1))
    nat = R.natural_pair(R.sub(p1, p0), m0, m1)
    assert (nat.case, nat.note) == (R.DEGENERATE, "behind")
    c = engine_segment(p0, p1, m0, m1, 1)
    assert c.case.tolist() == [0] and c.kind.tolist() == [spline.builder.bias.BEHIND]
    np.testing.assert_allclose(c.natural, [[0.5, 0.5]])


def test_reflected_solve_can_be_singular() -> None:
    # m0 = (1, 1), m1 = (-1, 1), d = (1, 0): x = 1/2, y = -1/2 (case ii); the
    # mirror (1, -1) is anti-parallel to m1, so x'(1, -1) + y'(-1, 1) = (1, 0)
    # has no solution: degenerate, magnitudes 1/2.
    c = engine_segment((0, 0), (1, 0), (1, 1), (-1, 1), 1)
    assert np.isfinite(c.segments).all()
    assert c.case.tolist() == [0]
    np.testing.assert_allclose(c.natural, [[0.5, 0.5]])


@settings(max_examples=50, deadline=None)
@given(s_segments(), tension_between(F(0), F(10)))
def test_s_shape_crosses_chord_line_once_at_half(data: tuple, t: Fraction) -> None:
    # By hand: mirrored apex equation, normal components: m1.n = m0.n =: k, so the
    # normal offset is k (h3 + h4) = k s (1 - s) (1 - 2 s) = k (s - 3 s^2 + 2 s^3).
    p0, p1, m0, m1, _ = data
    d = R.sub(p1, p0)
    nat = R.natural_pair(d, m0, m1)
    assert nat.case in (R.CASE_II, R.CASE_III)
    seg = reference_segment(p0, p1, m0, m1, t)
    normal = [R.cross(d, a) for a in power_basis(seg)]
    normal[0] = R.cross(d, R.sub(seg[0], p0))
    k = R.cross(d, R.mul(t, nat.m0))
    assert normal == [0, k, -3 * k, 2 * k] and k != 0
    e = engine_segment(p0, p1, m0, m1, t)
    assert e.case[0] in (2, 3)
    q = bernstein(e.segments, np.linspace(0, 1, 1001))[0] - np.array([float(v) for v in p0])
    off = float(d[0]) * q[:, 1] - float(d[1]) * q[:, 0]
    inner = off[1:-1]
    assert np.count_nonzero(np.sign(inner[1:]) != np.sign(inner[:-1])) in (1, 2)  # 2: s = 1/2 hit
    assert abs(off[500]) <= 1e-9 * np.abs(off).max()


@settings(max_examples=50, deadline=None)
@given(s_segments(), tension_between(F(0), F(10)))
def test_s_shape_crossing_on_the_chord_segment_iff_t_gap_at_most_4(
    data: tuple, t: Fraction
) -> None:
    # Q = B(1/2) = (p0 + p1)/2 + (m0 - m1)/8; along the chord, with a the chord
    # parameter of the mirrored apex (m0.d + m1.d = |d|^2 before tension):
    # q = 1/2 + t (2a - 1) / 8, on the segment S iff t |2a - 1| <= 4.
    p0, p1, m0, m1, apex = data
    d = R.sub(p1, p0)
    seg = reference_segment(p0, p1, m0, m1, t)
    q = R.dot(R.sub(poly_at(power_basis(seg), F(1, 2)), p0), d) / R.dot(d, d)
    a = R.dot(R.sub(apex, p0), d) / R.dot(d, d)
    assert q == F(1, 2) + t * (2 * a - 1) / 8
    assert (0 <= q <= 1) == (t * abs(2 * a - 1) <= 4)


def test_s_shape_crossing_can_miss_the_chord_segment_at_default_tension() -> None:
    # Mirrored apex (2, -1) over the chord (0,0)-(1,0): m0 = (2, 1), m1 = (-1, 1);
    # x = 1/3, y = -1/3 (case ii), x' = y' = 1, a = 2: q = 1/2 + 2 * 3/8 = 5/4.
    c = paper_build([[0, 0], [1, 0]], tangents="given", given_tangents=[[2, 1], [-1, 1]])
    assert c.case.tolist() == [2]
    np.testing.assert_allclose(c.segments[0], [[0, 0], [4 / 3, 2 / 3], [5 / 3, -2 / 3], [1, 0]])
    s = np.linspace(0, 1, 2001)
    y = bernstein(c.segments, s)[0, :, 1]
    x = bernstein(c.segments, s)[0, :, 0]
    on_chord = (np.abs(y) <= 1e-12) & (s > 0) & (s < 1)
    np.testing.assert_allclose(x[on_chord], [1.25])
    assert np.count_nonzero(np.sign(y[2:-1]) != np.sign(y[1:-2])) <= 2


@settings(max_examples=50, deadline=None)
@given(s_segments(), tension_between(F(0), F(10)))
def test_s_shape_equal_deviation_from_the_chord_line(data: tuple, t: Fraction) -> None:
    # normal offset f(s) = k s(1-s)(1-2s): f(1 - s) = -f(s) exactly; its maximum
    # is |k| sqrt(3)/18 at s = (3 -+ sqrt(3))/6 (hand computation).
    p0, p1, m0, m1, _ = data
    d = R.sub(p1, p0)
    seg = reference_segment(p0, p1, m0, m1, t)
    for s in (F(1, 9), F(1, 4), F(2, 5)):
        left, right = poly_at(power_basis(seg), s), poly_at(power_basis(seg), 1 - s)
        assert R.cross(d, R.sub(left, p0)) == -R.cross(d, R.sub(right, p0))
    c = engine_segment(p0, p1, m0, m1, t)
    s = np.linspace(0, 1, 4001)
    q = bernstein(c.segments, s)[0] - np.array([float(v) for v in p0])
    h = math.hypot(float(d[0]), float(d[1]))
    off = (float(d[0]) * q[:, 1] - float(d[1]) * q[:, 0]) / h
    m0e = 3 * (c.segments[0, 1] - c.segments[0, 0])
    peak = abs(float(d[0]) * m0e[1] - float(d[1]) * m0e[0]) / h * math.sqrt(3) / 18
    left, right = np.abs(off[s < 0.5]).max(), np.abs(off[s > 0.5]).max()
    np.testing.assert_allclose([left, right], [peak, peak], rtol=1e-5)
    # floats: rounding of coordinates of size `scale` (the exact check is above)
    scale = float(np.abs(c.segments).max())
    np.testing.assert_allclose(left, right, rtol=1e-12, atol=1e-14 * scale)


def test_s_shape_distance_to_the_chord_segment_is_not_symmetric() -> None:
    # The same case ii segment as above: it overhangs p1, so its distance to the
    # closed segment S (not the line) differs on the two sides of Q.
    c = paper_build([[0, 0], [1, 0]], tangents="given", given_tangents=[[2, 1], [-1, 1]])
    s = np.linspace(0, 1, 20001)
    q = bernstein(c.segments, s)[0]
    dist = np.hypot(q[:, 0] - np.clip(q[:, 0], 0, 1), q[:, 1])
    assert dist[s > 0.5].max() - dist[s < 0.5].max() > 0.1


@settings(max_examples=50, deadline=None)
@given(s_segments(), tension_between(F(0), F(10)))
@example(((F(-4), F(-3)), (F(12), F(8)), (F(-3327, 3016), F(-1179, 1508)), (F(19, 8), F(13, 8)),
          (F(-7), F(-5))), F(1))  # B'(1/2) 0.15 long from terms near 30: rounding  # fmt: skip
def test_s_shape_tangent_at_crossing_perpendicular_at_6_not_3(data: tuple, t: Fraction) -> None:
    # B'(1/2) = 3/2 d - (m0 + m1)/4 and (m0 + m1).d = t |d|^2, so
    # B'(1/2).d = |d|^2 (3/2 - t/4): zero at t = 6; at t = 3 it is 3/4 |d|^2.
    p0, p1, m0, m1, _ = data
    d = R.sub(p1, p0)
    for tt in (t, F(3), F(6)):
        seg = reference_segment(p0, p1, m0, m1, tt)
        assert R.dot(derivative_at(seg, F(1, 2)), d) == R.dot(d, d) * (F(3, 2) - tt / 4)
    e = engine_segment(p0, p1, m0, m1, 6).segments
    v = bernstein_derivative(e, np.array([0.5]))[0, 0]
    dv = np.array([float(d[0]), float(d[1])])
    # B'(1/2) = 3/2 d - (m0 + m1)/4 in floats: rounding is relative to the larger of the
    # terms, not to their difference (long tangents cancelling to a short B'(1/2))
    terms = max(
        np.hypot(*v), 1.5 * np.hypot(*dv), *(float(np.hypot(*map(float, m))) for m in (m0, m1))
    )
    assert abs(v @ dv) <= 1e-12 * terms * np.hypot(*dv)
    assert np.hypot(*v) > 0


# --- the convexity theorem ------------------------------------------------------------


def convex_hull(points: list[tuple[int, int]]) -> list[tuple[int, int]]:
    """Andrew's monotone chain, counter-clockwise, collinear points dropped."""
    pts = sorted(set(points))

    def half(seq: list[tuple[int, int]]) -> list[tuple[int, int]]:
        out: list[tuple[int, int]] = []
        for q in seq:
            while len(out) >= 2 and R.cross(R.sub(out[-1], out[-2]), R.sub(q, out[-2])) <= 0:
                out.pop()
            out.append(q)
        return out

    lower, upper = half(pts), half(pts[::-1])
    return lower[:-1] + upper[:-1]


def turning(segments: np.ndarray, per_segment: int = 64) -> np.ndarray:
    """Signed angles between consecutive sampled tangent directions, cyclically."""
    s = np.arange(per_segment) / per_segment
    v = bernstein_derivative(segments, s).reshape(-1, 2)
    w = np.roll(v, -1, axis=0)
    return np.arctan2(v[:, 0] * w[:, 1] - v[:, 1] * w[:, 0], np.einsum("ij,ij->i", v, w))


def winding(segments: np.ndarray, q: np.ndarray, per_segment: int = 64) -> int:
    """Winding number of the densely sampled closed curve around ``q``."""
    ring = bernstein(segments, np.arange(per_segment) / per_segment).reshape(-1, 2) - q
    nxt = np.roll(ring, -1, axis=0)
    ang = np.arctan2(
        ring[:, 0] * nxt[:, 1] - ring[:, 1] * nxt[:, 0], np.einsum("ij,ij->i", ring, nxt)
    )
    return round(ang.sum() / (2 * math.pi))


def is_convex_curve(segments: np.ndarray) -> bool:
    a = turning(segments)
    return bool((a >= -1e-12).all() and abs(a.sum() - 2 * math.pi) < 1e-9)


hulls = st.lists(st.tuples(st.integers(0, 60), st.integers(0, 60)), min_size=3, max_size=14)


@settings(max_examples=80, deadline=None)
@given(hulls, st.floats(0.01, 3.0))
def test_convex_polygon_gives_convex_curve_containing_it(cloud: list, t: float) -> None:
    poly = convex_hull(cloud)
    assume(len(poly) >= 3)
    c = paper_build(poly, closed=True, tension=t)
    assert (c.case == 1).all()
    assert is_convex_curve(c.segments)
    np.testing.assert_array_equal(c.segments[:, 0], np.array(poly, dtype=float))
    p = np.array(poly, dtype=float)
    for mid in 0.5 * (p + np.roll(p, -1, axis=0)):
        assert winding(c.segments, mid) == 1


@settings(max_examples=60, deadline=None)
@given(hulls, st.floats(0.01, 3.0), st.sampled_from(["centripetal", "chordal", "bisector"]))
def test_convexity_also_holds_for_the_other_heuristics(
    cloud: list, t: float, tangents: str
) -> None:
    # beyond the paper, found by search: convex for all three; chordal tangents can
    # leave the tangent triangle (anti-parallel on the right isosceles triangle's
    # hypotenuse), so some of its segments are degenerate, yet the curve stays convex
    poly = convex_hull(cloud)
    assume(len(poly) >= 3)
    c = paper_build(poly, closed=True, tension=t, tangents=tangents)
    assert tangents == "chordal" or (c.case == 1).all()
    assert is_convex_curve(c.segments)


def test_chordal_tangents_can_be_anti_parallel_on_a_convex_polygon() -> None:
    # (0,0), (1,0), (0,1): chordal g at (1,0) = (1,0) - (0,1)/(1 + sqrt 2) + (-1,1)/sqrt 2,
    # along (1,1); at (0,1) along (-1,-1) by symmetry: anti-parallel over the hypotenuse
    c = paper_build([[0, 0], [1, 0], [0, 1]], closed=True, tangents="chordal")
    assert c.case.tolist() == [1, 0, 1] and c.kind[1] == spline.builder.bias.ANTI
    np.testing.assert_allclose(c.directions[1], [[R2 / 2, R2 / 2], [-R2 / 2, -R2 / 2]])
    assert is_convex_curve(c.segments)


def test_convexity_needs_tension_below_3() -> None:
    # above 3 each case i segment has two inflections (see above): not convex
    square = [[0, 0], [3, 0], [3, 3], [0, 3]]
    assert is_convex_curve(paper_build(square, closed=True, tension=2.9).segments)
    assert not is_convex_curve(paper_build(square, closed=True, tension=4).segments)


def test_unbiased_curve_of_a_convex_polygon_can_be_non_convex() -> None:
    # convex: edge crosses 8, 1, 9, 16 > 0; edges 8, 1, sqrt 2, sqrt 53 (unequal)
    poly = [[0, 0], [8, 0], [8, 1], [7, 2]]
    assert all(
        R.cross(R.sub(poly[i], poly[i - 1]), R.sub(poly[(i + 1) % 4], poly[i])) > 0
        for i in range(4)
    )
    plain = paper_build(poly, closed=True, bias="none", tension=1)
    a = turning(plain.segments)
    assert a.min() < -1e-3  # the direction turns back
    assert np.abs(a).sum() > 2 * math.pi + 1.0
    assert is_convex_curve(paper_build(poly, closed=True).segments)


# --- formulation (C): C1 as printed, G1 in fact -------------------------------------


def test_natural_bias_is_g1_not_c1() -> None:
    # (0,0), (1,1), (3,1), (4,0): at (1,1) segment 0 arrives with (3/4, 1/4) * 2
    # and segment 1 leaves with (1, 1/3) * 2 (hand computation, test_curve): the
    # same direction, different lengths.
    c = paper_build([[0, 0], [1, 1], [3, 1], [4, 0]])
    arriving = 3 * (c.segments[0, 3] - c.segments[0, 2])
    leaving = 3 * (c.segments[1, 1] - c.segments[1, 0])
    np.testing.assert_allclose(arriving, [1.5, 0.5])
    np.testing.assert_allclose(leaving, [2.0, 2 / 3])
    assert abs(arriving[0] * leaving[1] - arriving[1] * leaving[0]) < 1e-15


# --- the engine is the paper: comparison with the reference ---------------------------


def distinct(points: list[tuple[int, int]], closed: bool) -> list[tuple[int, int]]:
    """Drop repeated consecutive points (and, closed, copies of the first at the end)."""
    out: list[tuple[int, int]] = []
    for q in points:
        if not out or q != out[-1]:
            out.append(q)
    while closed and len(out) > 1 and out[-1] == out[0]:
        out.pop()
    return out


def assert_matches_reference(points: list, closed: bool, tension: object, ends: str) -> None:
    kept = distinct([tuple(q) for q in points], closed)
    assume(len(kept) >= (3 if closed else 2) and (closed or ends == "parabola" or len(kept) >= 4))
    tens = tension if tension is not None else 2
    if isinstance(tension, list):
        firsts = [i for i, q in enumerate(points) if i == 0 or tuple(q) != tuple(points[i - 1])]
        tens = [tension[i] for i in firsts][: len(kept)]
    for bound in (None, R.BOUND):  # the paper's rule, and the default bound on it
        segs, recs = R.natural_segments(R.fractions(kept), closed, tens, ends=ends, bound=bound)
        c = spline.build(points, closed=closed, tension=tension, ends=ends, bound=bound)
        np.testing.assert_array_equal(c.points, np.array(kept, dtype=float))
        ref = np.array(R.as_floats(segs), dtype=float).reshape(-1, 4, 2)
        assert c.segments.shape == ref.shape
        for got, want in zip(c.segments, ref, strict=True):
            np.testing.assert_allclose(got, want, rtol=1e-9, atol=1e-9 * np.abs(want).max())
        labels = [(int(a), r.case) for a, r in zip(c.case, recs, strict=True)]
        assert all(a == b for a, b in labels)


point_lists = st.lists(st.tuples(st.integers(-6, 6), st.integers(-6, 6)), min_size=2, max_size=9)


@settings(max_examples=200, deadline=None)
@given(point_lists, st.booleans(), st.sampled_from(["parabola", "paper"]))
@example([(0, 0), (1, 0), (2, 0), (3, 0)], False, "parabola")  # collinear
@example([(0, 0), (4, 0), (1, 0), (5, 0), (2, 0)], True, "parabola")  # collinear, back and forth
@example([(0, 0), (3, 1), (0, 0), (2, 2)], False, "parabola")  # hairpin: zero tangent
@example([(0, 0), (1, 1), (2, 0), (3, 1), (4, 0), (5, 1)], False, "paper")  # zigzag, S-shapes
@example([(5, 5), (-3, -3), (3, -1), (-1, 3)], True, "parabola")  # parallel tangents
@example([(0, 0), (10, 0), (10, 1), (0, 1)], True, "parabola")  # unequal chords
def test_engine_matches_reference(points: list, closed: bool, ends: str) -> None:
    assert_matches_reference(points, closed, None, ends)


@settings(max_examples=60, deadline=None)
@given(point_lists, st.booleans(), st.data())
def test_engine_matches_reference_per_point_tension(
    points: list, closed: bool, data: st.DataObject
) -> None:
    quarter = st.integers(0, 16).map(lambda k: k / 4)
    tension = data.draw(st.lists(quarter, min_size=len(points), max_size=len(points)))
    assert_matches_reference(points, closed, tension, "parabola")


@settings(max_examples=60, deadline=None)
@given(
    st.lists(
        st.tuples(st.integers(-(10**6), 10**6), st.integers(-(10**6), 10**6)),
        min_size=3,
        max_size=12,
    ),
    st.booleans(),
)
def test_engine_matches_reference_generic_points(raw: list, closed: bool) -> None:
    points = [(x / 1e4, y / 1e4) for x, y in raw]
    assert_matches_reference(points, closed, None, "parabola")
