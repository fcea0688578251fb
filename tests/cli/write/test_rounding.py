"""cli.write.rounding: the precision and flattening of ``sample``, from the bound by hand."""

from __future__ import annotations

import math

import pytest

from cli.write import rounding


def test_rounding_is_half_a_unit_of_the_last_decimal_on_both_axes():
    for p in range(18):
        assert rounding.rounding(p) == pytest.approx(math.hypot(0.5, 0.5) * 10.0**-p, rel=1e-15)


def test_rounding_precision_is_the_fewest_decimals_within_the_bound():
    for bound in (1.0, 0.3, 1e-3, 7.07e-5, 1e-9, 1e-16):
        p = rounding.rounding_precision(bound)
        assert p is not None and math.hypot(0.5, 0.5) * 10.0**-p <= bound
        assert p == 0 or math.hypot(0.5, 0.5) * 10.0 ** -(p - 1) > bound
    assert rounding.rounding_precision(1e-18) is None


@pytest.mark.parametrize(
    ("default", "given", "how", "want"),
    [
        (2, None, ("per_segment", 16), 2),  # no bound: the extent's rule alone
        (2, None, ("tolerance", 1e-4), 5),  # 0.707e-5 <= 1e-5 (a tenth), 0.707e-4 is not
        (2, None, ("spacing", 1.0), 3),  # 0.707e-3 <= 1e-3 (a thousandth)
        (7, None, ("tolerance", 1.0), 7),  # the extent's rule is finer: it stays
        (2, 1, ("tolerance", 1e-6), 1),  # --precision is the caller's
        (2, None, ("tolerance", 1e-30), 17),  # finer than 17 decimals: 17, the most
    ],
)
def test_sample_precision(default, given, how, want):
    assert rounding.sample_precision(default, given, how) == want


def test_flattening_leaves_room_for_the_rounding():
    r = math.hypot(0.5, 0.5) * 1e-3
    assert rounding.flattening(0.01, 3) == pytest.approx(0.01 - r, rel=1e-15)
    assert rounding.flattening(0.01, 2) == 0.005  # r = 0.0071 > E/2: half, and a warning
    assert rounding.coarse_rounding(2, ("tolerance", 0.01)) == (
        "warning: --precision 2 moves points by up to 0.00707, more than half of --tolerance "
        "0.01: the written polyline may be 0.0121 from the curve"
    )
    assert rounding.coarse_rounding(3, ("tolerance", 0.01)) is None
    assert rounding.coarse_rounding(0, ("spacing", 0.5)) is None
