"""Bias modes: natural (every case and degenerate kind, by hand), none, manual."""

from __future__ import annotations

import math

import numpy as np
import pytest

import spline
from spline.builder.bias import (
    ALONG,
    ANTI,
    BEHIND,
    CASES,
    COLLINEAR,
    KINDS,
    MODES,
    ZERO,
    magnitudes,
    natural,
)

R2, R5 = math.sqrt(2), math.sqrt(5)


def one(d: list, m0: list, m1: list) -> natural:  # type: ignore[valid-type]
    return natural(np.array([d], float), np.array([m0], float), np.array([m1], float))


def test_names() -> None:
    assert MODES == ("natural", "none", "manual")
    assert CASES == ("degenerate", "i", "ii", "iii")
    assert KINDS == (None, "collinear", "along-chord", "anti-parallel", "behind", "zero-tangent")


# (chord, m0, m1) -> (case, kind, a0, a1, x, y); every row solved by hand in its comment
NATURAL = [
    # x(1,1) + y(1,-1) = (2,0): x = y = 1; a = x |m| = sqrt 2 each
    ([2, 0], [1, 1], [1, -1], 1, 0, R2, R2, 1, 1),
    # apex (1,2) over (0,0)-(3,0): m0 = (2,4) = 2 (1,2), m1 = (1,-1) = (2,-2)/2:
    # x = 1/2, y = 2; a0 = |(1,2)| = sqrt 5, a1 = |(2,-2)| = 2 sqrt 2
    ([3, 0], [2, 4], [1, -1], 1, 0, R5, 2 * R2, 0.5, 2),
    # x(2,1) + y(-1,1) = (1,0): x = 1/3, y = -1/3 (ii); mirrored (2,-1): x' = y' = 1
    ([1, 0], [2, 1], [-1, 1], 2, 0, R5, R2, 1, 1),
    # x(-1,1) + y(2,1) = (1,0): x = -1/3, y = 1/3 (iii); mirrored (-1,-1): x' = y' = 1
    ([1, 0], [-1, 1], [2, 1], 3, 0, R2, R5, 1, 1),
    # same direction (1,1), (1,1): mirrored (1,-1): x' = y' = 1/2 (case ii, the limit)
    ([1, 0], [1, 1], [1, 1], 2, 0, R2 / 2, R2 / 2, 0.5, 0.5),
    # anti-parallel: degenerate, |C|/2 = 1/2 each
    ([1, 0], [1, 1], [-1, -1], 0, ANTI, 0.5, 0.5, 0.5 / R2, 0.5 / R2),
    # x(-1,1) + y(-1,-1) = (1,0): x = y = -1/2, behind
    ([1, 0], [-1, 1], [-1, -1], 0, BEHIND, 0.5, 0.5, 0.5 / R2, 0.5 / R2),
    # case ii, mirrored solve x' = y' = -1/3 < 0: behind
    ([1, 0], [-1, 1], [-2, 1], 0, BEHIND, 0.5, 0.5, 0.5 / R2, 0.5 / R5),
    # m0 along the chord (forwards or backwards)
    ([2, 0], [3, 0], [1, 1], 0, ALONG, 1, 1, 1 / 3, 1 / R2),
    ([2, 0], [1, 1], [-3, 0], 0, ALONG, 1, 1, 1 / R2, 1 / 3),
    # both along: collinear
    ([2, 0], [3, 0], [-1, 0], 0, COLLINEAR, 1, 1, 1 / 3, 1),
    # a zero tangent: the chord's direction, x undefined
    ([0, 2], [0, 0], [1, 1], 0, ZERO, 1, 1, np.nan, 1 / R2),
]


@pytest.mark.parametrize(("d", "m0", "m1", "case", "kind", "a0", "a1", "x", "y"), NATURAL)
def test_natural_by_hand(
    d: list, m0: list, m1: list, case: int, kind: int, a0: float, a1: float, x: float, y: float
) -> None:
    nat = one(d, m0, m1)
    assert (int(nat.case[0]), int(nat.kind[0])) == (case, kind)
    np.testing.assert_allclose([nat.a0[0], nat.a1[0]], [a0, a1], rtol=1e-14)
    np.testing.assert_allclose([nat.x[0], nat.y[0]], [x, y], rtol=1e-14)


def test_zero_tangent_takes_the_chord_direction() -> None:
    nat = one([0, 2], [0, 0], [1, 1])
    np.testing.assert_allclose(nat.e0[0], [0, 1])
    np.testing.assert_allclose(nat.e1[0], [1 / R2, 1 / R2])


def test_natural_is_vectorised_row_by_row() -> None:
    d = np.array([row[0] for row in NATURAL], float)
    m0 = np.array([row[1] for row in NATURAL], float)
    m1 = np.array([row[2] for row in NATURAL], float)
    nat = natural(d, m0, m1)
    assert nat.case.tolist() == [row[3] for row in NATURAL]
    np.testing.assert_allclose(nat.a0, [row[5] for row in NATURAL], rtol=1e-14)


def test_natural_magnitudes_do_not_depend_on_the_tangent_lengths() -> None:
    base = one([3, 1], [1, 2], [2, -3])
    scaled = one([3, 1], [10, 20], [0.2, -0.3])
    np.testing.assert_allclose([scaled.a0, scaled.a1], [base.a0, base.a1], rtol=1e-14)


@pytest.mark.parametrize(
    ("m0", "m1"),
    [
        ([1, 1], [-1, 1]),  # case ii, mirror (1,-1) anti-parallel to m1
        ([0, 1], [0, 1]),  # same direction, perpendicular to the chord: mirror is -m0
    ],
)
def test_singular_mirrored_solve_is_degenerate(m0: list, m1: list) -> None:
    # specification: "both solves singular ... -> degenerate: both magnitudes |C|/2"
    nat = one([1, 0], m0, m1)
    assert nat.case.tolist() == [0]
    np.testing.assert_allclose([nat.a0[0], nat.a1[0]], [0.5, 0.5])


def test_singular_mirrored_solve_through_build() -> None:
    # a closed Catmull-Rom quadrilateral whose segment 1 has T0 = (1,1), T1 = (-1,1)
    # over the chord (0,0)-(1,0): degenerate, magnitudes 1/2, tension 2, so the
    # handles are the unit directions / 3: r = 1 / (3 sqrt 2)
    c = spline.build([[-1, -2], [0, 0], [1, 0], [-2, 2]], closed=True)
    assert c.case[1] == 0
    r = 1 / (3 * R2)
    np.testing.assert_allclose(c.segments[1], [[0, 0], [r, r], [1 + r, -r], [1, 0]])


def test_parallel_same_direction_is_case_ii() -> None:
    # specification: "T0 parallel to T1 (same direction), not along C -> reflected
    # solve (case ii, the limit)"; (1,-1), (1,-1) over (1,0): x' = y' = 1/2
    nat = one([1, 0], [1, -1], [1, -1])
    np.testing.assert_allclose([nat.a0[0], nat.a1[0]], [R2 / 2, R2 / 2])
    assert nat.case.tolist() == [2]


def test_none_and_manual_magnitudes() -> None:
    d = np.array([[3.0, 4.0], [1.0, 0.0]])
    m0 = np.array([[1.0, 1.0], [0.0, 2.0]])
    m1 = np.array([[6.0, 8.0], [1.0, 1.0]])
    nat = natural(d, m0, m1)
    b = np.array([0.5, -0.25])
    a0, a1 = magnitudes("none", d, m0, m1, nat, b)
    np.testing.assert_allclose([a0, a1], [[R2, 2.0], [10.0, R2]])
    # |m_i| = (1 + b) h, |m'_j| = (1 - b) h with h = 5, 1
    a0, a1 = magnitudes("manual", d, m0, m1, nat, b)
    np.testing.assert_allclose([a0, a1], [[7.5, 0.75], [2.5, 1.25]])
    a0, a1 = magnitudes("natural", d, m0, m1, nat, b)
    np.testing.assert_array_equal([a0, a1], [nat.a0, nat.a1])


def test_manual_bias_through_build() -> None:
    # (0,0), (4,0), (4,3) closed: catmull-rom directions, |m| = t (1 +- b) h
    p = [[0, 0], [4, 0], [4, 3]]
    b = [0.5, 0.0, -0.5]
    c = spline.build(p, closed=True, bias="manual", bias_value=b, tension=2)
    h = np.array([4.0, 3.0, 5.0])
    lengths0 = 3 * np.hypot(*(c.segments[:, 1] - c.segments[:, 0]).T)
    lengths1 = 3 * np.hypot(*(c.segments[:, 3] - c.segments[:, 2]).T)
    np.testing.assert_allclose(lengths0, 2 * (1 + np.array(b)) * h)
    np.testing.assert_allclose(lengths1, 2 * (1 - np.array(b)) * h)


def test_records_are_kept_whatever_the_mode() -> None:
    p = [[0, 0], [1, 1], [3, 1], [4, 0]]
    nat = spline.build(p)
    for bias in ("none", "manual"):
        c = spline.build(p, bias=bias)
        np.testing.assert_array_equal(c.case, nat.case)
        np.testing.assert_array_equal(c.natural, nat.natural)


def test_quadratic_and_apex_records() -> None:
    # FOUR of test_curve: segment 1 apex (1,1) + (2/3)(1.5, 0.5) = (2, 4/3)
    p = [[0, 0], [1, 1], [3, 1], [4, 0]]
    c = spline.build(p)
    np.testing.assert_allclose(c.apex[1], [2, 4 / 3])
    assert c.quadratic.tolist() == [True, True, True]
    assert spline.build(p, tension=2.5).quadratic.tolist() == [False, False, False]
    assert spline.build(p, bias="none", tension=2).quadratic.tolist() == [False, False, False]
    t = [2, 2, 3, 2]
    assert spline.build(p, tension=t).quadratic.tolist() == [True, False, False]
