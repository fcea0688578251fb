"""Arc length and its inverse against closed forms and an adaptive quadrature reference."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import quad

import spline
from spline import length as L

CUSP = np.array([[0, 0], [1, 1], [0, 1], [1, 0]], dtype=float)  # B'(1/2) = 0


def speed(seg, s):
    """|B'(s)| ``(m,)`` from the power basis, written out by hand (independent of spline)."""
    p0, c1, c2, p1 = np.asarray(seg, dtype=float)
    a1, a2, a3 = 3 * (c1 - p0), 3 * (p0 - 2 * c1 + c2), p1 - p0 + 3 * (c1 - c2)
    s = np.asarray(s, dtype=float)[..., None]
    v = a1 + 2 * a2 * s + 3 * a3 * s * s
    return np.hypot(v[..., 0], v[..., 1])


def breakpoints(seg, a=0.0, b=1.0):
    """[a, b] split at the critical points of |B'|^2 and graded by 10 towards them."""
    p0, c1, c2, p1 = np.asarray(seg, dtype=float)
    a1, a2, a3 = 3 * (c1 - p0), 3 * (p0 - 2 * c1 + c2), p1 - p0 + 3 * (c1 - c2)
    poly = np.polynomial.Polynomial
    f = sum(poly([a1[d], 2 * a2[d], 3 * a3[d]]) ** 2 for d in range(2))
    f = f.trim(1e-14 * np.abs(f.coef).max())
    pts = {a, b}
    if f.deriv().degree() > 0:
        for r in f.deriv().roots():
            if abs(r.imag) < 0.1:
                c = float(r.real)
                pts.update(c + sg * 10.0**-j for j in range(0, 15) for sg in (-1, 1))
                pts.add(c)
    return np.array(sorted(x for x in pts if a <= x <= b))


def reference(seg, a=0.0, b=1.0):
    """int_a^b |B'|: 20-node Gauss-Legendre on 8 equal parts of each graded interval."""
    pts = breakpoints(seg, a, b)
    if len(pts) < 2:
        return 0.0
    edges = np.concatenate(
        [np.linspace(x, y, 9)[:-1] for x, y in zip(pts[:-1], pts[1:], strict=True)]
    )
    edges = np.append(edges, b)
    lo, hi = edges[:-1, None], edges[1:, None]
    x, w = np.polynomial.legendre.leggauss(20)
    return float(np.sum((hi - lo)[:, 0] / 2 * (speed(seg, (lo + hi) / 2 + (hi - lo) / 2 * x) @ w)))


coord = st.floats(-10, 10, allow_nan=False, allow_infinity=False)
segment = st.lists(st.tuples(coord, coord), min_size=4, max_size=4).map(np.array)


@st.composite
def near_cusp(draw):
    eps = 10.0 ** draw(st.floats(-12, -1))
    noise = np.array(draw(st.lists(st.tuples(coord, coord), min_size=4, max_size=4))) / 10
    scale = draw(st.floats(0.01, 100))
    return scale * (CUSP + eps * noise)


# ---------------------------------------------------------------- closed forms


def test_straight_uniform_line():
    seg = [[[0, 0], [1, 0], [2, 0], [3, 0]]]
    assert L.length(seg) == pytest.approx(3.0, rel=1e-14)


def test_straight_line_that_turns_back():
    # x(s) = 10 s^3 - 15 s^2 + 6 s by hand; it stops at s = (5 -+ sqrt 5) / 10
    seg = [[[0, 0], [2, 0], [-1, 0], [1, 0]]]
    x = np.polynomial.Polynomial([0, 6, -15, 10])
    s1, s2 = (5 - np.sqrt(5)) / 10, (5 + np.sqrt(5)) / 10
    expected = abs(x(s1)) + abs(x(s2) - x(s1)) + abs(1 - x(s2))
    assert L.length(seg) == pytest.approx(expected, rel=1e-12)


def test_exact_cusp_closed_form():
    # B' = 3 (1 - 2s) (1 - 2s, 1): L = 3 int_0^1 u sqrt(u^2 + 1) du = 2 sqrt 2 - 1
    assert L.length([CUSP]) == pytest.approx(2 * np.sqrt(2) - 1, rel=1e-13)


def test_natural_tension_six_cusp():
    c = spline.build([[0, 0], [1, 1], [2, 0]], tension=6)
    # segment 0 by hand: B' = 3 (1 - 2s) (1 - 2s, 2 (1 - s)); u = 1 - 2s
    f = lambda u: 1.5 * abs(u) * np.sqrt(2 * u * u + 2 * u + 1)  # noqa: E731
    expected = quad(f, -1, 0, epsabs=0, epsrel=2e-14)[0] + quad(f, 0, 1, epsabs=0, epsrel=2e-14)[0]
    got = L.segment_lengths(c.segments)
    np.testing.assert_allclose(got, [expected, expected], rtol=1e-12)


def quadratic_length(q0, q1, q2):
    """Closed form of the quadratic Bezier arc length (the textbook antiderivative)."""
    a, b = q1 - q0, q0 - 2 * q1 + q2  # B'/2 = a + b s
    A, B, C = b @ b, 2 * (a @ b), a @ a
    F = lambda s: (  # noqa: E731
        (2 * A * s + B) * np.sqrt(A * s * s + B * s + C) / (4 * A)
        + (4 * A * C - B * B)
        / (8 * A**1.5)
        * np.log(2 * A * s + B + 2 * np.sqrt(A) * np.sqrt(A * s * s + B * s + C))
    )
    return 2 * (F(1.0) - F(0.0))


@pytest.mark.parametrize(
    "q", [[[0, 0], [1, 2], [3, 0]], [[0, 0], [5, 1], [1, 0.5]], [[-2, 1], [0, -3], [4, 4]]]
)
def test_degree_elevated_quadratic(q):
    q0, q1, q2 = np.array(q, dtype=float)
    seg = [[q0, q0 + 2 / 3 * (q1 - q0), q2 + 2 / 3 * (q1 - q2), q2]]
    assert L.length(seg) == pytest.approx(quadratic_length(q0, q1, q2), rel=1e-12)


def test_point_segment_has_zero_length():
    assert L.segment_lengths([[[1, 2]] * 4]).tolist() == [0.0]


# ------------------------------------------------------------- against quad


@settings(max_examples=100, deadline=None)
@given(segment)
def test_random_segment_matches_reference(seg):
    ref = reference(seg)
    assert L.length([seg]) == pytest.approx(ref, rel=1e-9, abs=1e-12)


@settings(max_examples=100, deadline=None)
@given(near_cusp())
def test_near_cusp_matches_reference(seg):
    assert L.length([seg]) == pytest.approx(reference(seg), rel=1e-9)


def test_plain_gauss_is_not_enough_on_a_cusp():
    # the reason for the splitting: 64-point Gauss-Legendre alone is off by ~1e-4
    x, w = np.polynomial.legendre.leggauss(64)
    plain = speed(CUSP, (x + 1) / 2) @ w / 2
    exact = 2 * np.sqrt(2) - 1
    assert abs(plain - exact) / exact > 1e-5
    assert abs(L.length([CUSP]) - exact) / exact < 1e-13


@settings(max_examples=60, deadline=None)
@given(st.lists(st.tuples(*[st.integers(-(2**20), 2**20)] * 2), min_size=4, max_size=12))
def test_translation_by_1e8_changes_nothing(ints):
    # dyadic coordinates: adding 1e8 is exact, so the curves are the same
    p = np.array(ints, dtype=float) / 1024
    k = (len(p) - 1) // 3
    seg = np.stack([p[3 * i : 3 * i + 4] for i in range(k)])
    base = L.segment_lengths(seg)
    moved = L.segment_lengths(seg + 1e8)
    np.testing.assert_allclose(moved, base, rtol=1e-9, atol=1e-12 * base.max())


@settings(max_examples=60, deadline=None)
@given(st.lists(segment, min_size=1, max_size=5), st.floats(0, 2 * np.pi))
def test_rotation_changes_nothing(segs, angle):
    seg = np.stack(segs)
    rot = np.array([[np.cos(angle), -np.sin(angle)], [np.sin(angle), np.cos(angle)]])
    base = L.segment_lengths(seg)
    np.testing.assert_allclose(L.segment_lengths(seg @ rot.T), base, rtol=1e-9, atol=1e-12)


@settings(max_examples=60, deadline=None)
@given(segment, st.sampled_from([-900, -600, -300, 300, 600]))
def test_tiny_and_huge_curves_scale_exactly(seg, e):
    # scaling by a power of two is exact: no overflow or underflow in the squared speeds
    seg = np.where(np.abs(seg) < 1e-6, 0.0, seg)  # keep the scaled values normal
    base = L.segment_lengths([seg])
    np.testing.assert_allclose(L.segment_lengths([np.ldexp(seg, e)]), np.ldexp(base, e), rtol=1e-14)


def test_cumulative_and_length_agree():
    c = spline.build([[0, 0], [1, 2], [3, 1], [4, 4], [2, 5]], closed=True)
    seg = c.segments
    ref = np.array([reference(s) for s in seg])
    cum = L.cumulative(seg)
    assert cum[0] == 0.0 and cum.shape == (len(seg) + 1,)
    np.testing.assert_allclose(np.diff(cum), ref, rtol=1e-11)
    assert L.length(seg) == cum[-1]
    np.testing.assert_allclose(L.segment_lengths(seg), ref, rtol=1e-11)


# ------------------------------------------------------------------ inverse


def arc_to(seg, index, s):
    """Reference arc length from the start to (index, s)."""
    before = sum(reference(x) for x in seg[:index])
    return before + reference(seg[index], 0.0, s)


@settings(max_examples=40, deadline=None)
@given(st.lists(st.one_of(segment, near_cusp()), min_size=1, max_size=3), st.floats(0, 1))
def test_parameter_at_length_inverts_the_reference(segs, frac):
    seg = np.stack(segs)
    total = L.length(seg)
    index, s = L.parameter_at_length(seg, [frac * total])
    assert 0 <= index[0] < len(seg) and 0.0 <= s[0] <= 1.0
    assert arc_to(seg, int(index[0]), float(s[0])) == pytest.approx(
        frac * total, rel=1e-9, abs=1e-9 * total
    )


def test_parameter_at_length_on_the_cusp():
    # by hand, u = |1 - 2s|: L(s) = (2^1.5 - (u^2 + 1)^1.5) / 2 before the cusp at s = 1/2,
    # L/2 + ((u^2 + 1)^1.5 - 1) / 2 after it
    total = 2 * np.sqrt(2) - 1
    targets = np.array([0.0, 0.25, 0.5, 0.9, 1.0]) * total
    index, s = L.parameter_at_length([CUSP], targets)
    u = np.abs(1 - 2 * s)
    arc = np.where(
        s <= 0.5, (2**1.5 - (u * u + 1) ** 1.5) / 2, total / 2 + ((u * u + 1) ** 1.5 - 1) / 2
    )
    np.testing.assert_allclose(arc, targets, atol=1e-14)
    # at the cusp the length is quadratic in s: s is known to about sqrt(1e-16)
    assert s[0] == 0.0 and s[2] == pytest.approx(0.5, abs=1e-7) and s[4] == 1.0
    assert index.tolist() == [0] * 5


def test_parameter_at_length_ends_and_order():
    c = spline.build([[0, 0], [1, 2], [3, 1], [4, 4]])
    total = L.length(c.segments)
    targets = np.linspace(0, total, 101)
    index, s = L.parameter_at_length(c.segments, targets)
    assert (index[0], s[0]) == (0, 0.0)
    assert (index[-1], s[-1]) == (2, 1.0)
    key = index + s
    assert np.all(np.diff(key) > 0)
    assert index.dtype == np.intp


def test_parameter_at_length_skips_zero_length_segments():
    seg = np.array(
        [[[0, 0], [1, 0], [2, 0], [3, 0]], [[3, 0]] * 4, [[3, 0], [3, 1], [3, 2], [3, 3]]]
    )
    targets = [1.5, 3.0 - 1e-9, 3.0, 3.0 + 1e-9, 4.5, 6.0]
    index, s = L.parameter_at_length(seg, targets)
    assert 1 not in index.tolist()
    assert index.tolist()[:2] + index.tolist()[3:] == [0, 0, 2, 2, 2]
    x = [casteljau(seg[i], si) for i, si in zip(index, s, strict=True)]
    np.testing.assert_allclose(
        x, [[1.5, 0], [3 - 1e-9, 0], [3, 0], [3, 1e-9], [3, 1.5], [3, 3]], atol=1e-12
    )


def casteljau(seg, s):
    p = np.asarray(seg, dtype=float)
    for _ in range(3):
        p = (1 - s) * p[:-1] + s * p[1:]
    return p[0]


# --------------------------------------------------------------- validation


@pytest.mark.parametrize(
    "bad, words",
    [
        ([[0, 0], [1, 1]], "shape"),
        (np.zeros((0, 4, 2)), "k >= 1"),
        ([[[0, 0], [1, np.nan], [2, 0], [3, 0]]], "finite"),
        ([[[0, 0], [1, 1e301], [2, 0], [3, 0]]], "1e+300"),
        ("abc", "numbers"),
    ],
)
def test_bad_segments(bad, words):
    with pytest.raises(spline.SplineError, match="`segments`") as err:
        L.length(bad)
    assert words in str(err.value)


@pytest.mark.parametrize("bad", [[-1.0], [3.5], [np.nan], [[1.0]], "x"])
def test_bad_lengths(bad):
    with pytest.raises(spline.SplineError, match="`lengths`"):
        L.parameter_at_length([[[0, 0], [1, 0], [2, 0], [3, 0]]], bad)


@settings(max_examples=40, deadline=None)
@given(segment, st.sampled_from([-700, -250, 250, 700]))
def test_far_outside_the_unscaled_range_the_lengths_still_scale_exactly(seg, e):
    # a segment far outside 2^+-200 sends the whole curve through the scaled path:
    # the other segment's length is the one of the unscaled path (to the last bits:
    # the matrix product's rounding depends on the block's width)
    seg = np.where(np.abs(seg) < 1e-6, 0.0, seg)
    got = L.segment_lengths([seg, np.ldexp(seg, e)])
    np.testing.assert_allclose(got[0], L.segment_lengths([seg])[0], rtol=1e-15, atol=0)
    np.testing.assert_allclose(got[1], np.ldexp(got[0], e), rtol=1e-15, atol=0)


def test_shape_length_is_length():
    from spline.analysis.inflection import shape_of

    c = spline.build(np.random.default_rng(2).normal(size=(500, 2)), closed=True)
    assert L.shape_length(shape_of(c.segments)) == L.length(c.segments)
    assert L.length(c.segments) == L.cumulative(c.segments)[-1]


def test_lengths_in_blocks_are_the_lengths_at_once(monkeypatch):
    import spline.length as module
    from spline.analysis.shape import shape_of

    rng = np.random.default_rng(4)
    c = spline.build(np.cumsum(rng.normal(size=(200, 2)), axis=0), closed=True, tension=3.0)
    sh = shape_of(c.segments)
    whole = module.shape_length(sh), module.shape_lengths(sh, np.array([0, 50, 199]))
    monkeypatch.setattr(module, "_SEGMENTS", 7)
    blocks = module.shape_length(sh), module.shape_lengths(sh, np.array([0, 50, 199]))
    assert whole[0] == blocks[0] and np.array_equal(whole[1], blocks[1])
