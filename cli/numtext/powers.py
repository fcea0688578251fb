"""``M * 10^e`` to the nearest double for many fields at once, exactly as ``float()`` rounds.

:func:`scale` takes each field's digits as an integer ``M < 2^64`` and its
power of ten ``e`` (exponent minus decimals) and gives the correctly rounded
double, or says that it cannot be sure; the caller then asks ``float()``.

Decisions:

* Exact (Clinger's fast path): when ``M`` is a double (no rounding from
  ``uint64``) and ``|e| <= 22``, ``10^|e|`` is exact too, so one IEEE multiply
  or divide rounds correctly.  ``M = 0`` is 0 for any ``e``.
* Else in double-double: ``M = hi + lo`` exactly (``lo`` the integer remainder
  of the rounding, below 2^11), ``10^e = P + Pl`` from a table made once with
  exact fractions (``|10^e - P - Pl| <= 2^-106 P``), the product by Dekker's
  split and two-product (no FMA needed), the small terms in plain doubles,
  then ``r + err`` by a fast two-sum, ``r`` the rounded value.  The terms left
  out or rounded weigh under ``10 * 2^-106 |r|``; with the bound
  :data:`_SLACK` ``|r|`` (far wider) ``r`` is the nearest double whenever
  ``|err| + bound`` is below half the gap to its neighbours.
* Not sure, for ``float()``: near a halfway point (that test fails, about one
  field in 2^36), ``r`` a power of two (the gap below is half the one above),
  ``|r|`` outside ``[2^-900, 2^1000]`` (subnormal or overflowing terms,
  overflow of ``r``) or ``e`` outside the table.
"""

from __future__ import annotations

from fractions import Fraction
from functools import cache

import numpy as np
from numpy.typing import NDArray

U64 = np.uint64
_EXACT = 22  # 10^22 < 2^53 * 2^22: the last exact power of ten
_EMIN, _EMAX = -275, 300  # 10^-275 > 2^-916: the table's low parts stay normal
_SPLIT = float(2**27 + 1)
_SLACK = 2.0**-90
_POW = np.array([float(10**k) for k in range(_EXACT + 1)])
_ABS = U64(2**63 - 1)
_EXP = U64(0x7FF << 52)
_MANT = U64(2**52 - 1)
_LOW_EXP, _RANGE = U64((1023 - 900) << 52), U64(1900 << 52)
_HALF_ULP = U64(53 << 52)
_TOP = float(2**64 - 2**11)  # the largest double below 2^64


@cache
def _powers() -> NDArray[np.float64]:
    """``P``, ``Pl`` and ``P``'s split halves ``Ph + Pt``, each by ``e - _EMIN``."""
    rows = []
    for e in range(_EMIN, _EMAX + 1):
        v = Fraction(10) ** e
        p = float(v)
        rows.append((p, float(v - Fraction(p))))
    t = np.array(rows)
    c = t[:, 0] * _SPLIT  # below 1.4e308: no overflow
    ph = c - (c - t[:, 0])
    return np.stack([t[:, 0], t[:, 1], ph, t[:, 0] - ph])


def scale(
    m: NDArray[np.uint64], e: NDArray[np.int64]
) -> tuple[NDArray[np.float64], NDArray[np.bool_]]:
    """The nearest doubles to ``m * 10^e`` and where that is not certain (values undefined)."""
    hi = np.minimum(m.astype(np.float64), _TOP)  # 2^64 has no uint64
    lo = (m - hi.astype(U64)).view(np.int64)  # exact: below 2^11 in size
    exact = lo == 0
    exact &= (np.abs(e) <= _EXACT) | (m == 0)
    if exact.all():
        return _exact(hi, e), np.zeros(len(m), bool)
    k = e - _EMIN
    inside = k.view(U64) <= U64(_EMAX - _EMIN)
    np.clip(k, 0, _EMAX - _EMIN, out=k)
    p, pl, ph, pt = (column[k] for column in _powers())
    with np.errstate(all="ignore"):
        c = hi * _SPLIT
        xh = c - (c - hi)
        xl = hi - xh
        a = hi * p
        b = ((xh * ph - a) + xh * pt + xl * ph) + xl * pt
        s = b + (hi * pl + lo.astype(np.float64) * p)
        r = a + s
        err = s - (r - a)
        bits = r.view(U64) & _ABS
        sure = (bits - _LOW_EXP) < _RANGE  # 2^-900 <= |r| < 2^1000 (else it wraps)
        sure &= (bits & _MANT) != 0
        sure &= inside
        # |err| + _SLACK |r| < half the gap, as _SLACK |r| < 2^-36 half
        limit = ((bits & _EXP) - _HALF_ULP).view(np.float64)
        limit *= 1 - 2.0**-36
        sure &= np.abs(err) < limit
    if exact.any():
        r[exact] = _exact(hi[exact], e[exact])
        sure |= exact
    return r, ~sure


def _exact(hi: NDArray[np.float64], e: NDArray[np.int64]) -> NDArray[np.float64]:
    """``hi * 10^e`` in one rounding: ``hi`` and ``10^|e|`` are exact, one factor is 1."""
    x: NDArray[np.float64] = hi * _POW[np.clip(e, 0, _EXACT)]
    x /= _POW[np.clip(-e, 0, _EXACT)]
    return x
