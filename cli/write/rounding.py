"""The rounding budget: how far the written text may move a point (``sample``, and the curve
of ``--simplify``).

Notation: ``P`` decimals, ``r = 0.5 sqrt(2) 10^-P`` the most a point moves
when both coordinates are rounded to ``P`` decimals, ``E`` the tolerance,
``D`` the spacing.

Decisions:

* The default precision keeps ``r`` within a tenth of ``--tolerance`` or a
  thousandth of ``--spacing`` (:data:`SHARE`), on top of the rule every
  command follows (1e-4 of the drawing's size).
* With ``--tolerance E`` the curve is flattened within ``E - r``, so that the
  polyline as written is within ``E``.  With ``--simplify TOL`` the curve is
  fitted within ``0.99 TOL`` and the control points rounded within
  ``TOL / 100`` (:data:`SHARE`, :func:`fitted`); an explicit coarser
  ``--precision`` is warned about.  An explicit ``--precision`` with
  ``r > E / 2`` cannot keep that promise: the curve is flattened within
  ``E / 2``, rounded as asked, and the caller is warned.
"""

from __future__ import annotations

from ..numtext.formatter import MAX_PRECISION

# the sampling's (or the fit's) bound over the rounding's
SHARE = {"tolerance": 10, "spacing": 1000, "simplify": 100}


def rounding(precision: int) -> float:
    """``r``: how far rounding both coordinates to ``P`` decimals can move a point.

    >>> rounding(2)
    0.007071067811865476
    """
    return float(0.5 * 2.0**0.5 * 10.0**-precision)


def rounding_precision(bound: float) -> int | None:
    """Fewest decimals with ``r <= bound``; None when 17 decimals are not enough.

    >>> rounding_precision(1e-3), rounding_precision(0.5), rounding_precision(1e-30)
    (3, 1, None)
    """
    return next((p for p in range(MAX_PRECISION + 1) if rounding(p) <= bound), None)


def sample_precision(default: int, given: int | None, how: tuple[str, float]) -> int:
    """``--precision`` if given, else ``default`` raised until ``r`` fits the sampling's share.

    >>> sample_precision(2, None, ("tolerance", 1e-4)), sample_precision(2, 1, ("spacing", 1.0))
    (5, 1)
    """
    kind, value = how
    if given is not None:
        return given
    if kind not in SHARE:
        return default
    needed = rounding_precision(value / SHARE[kind])  # None: finer than 17 decimals can write
    return max(default, MAX_PRECISION if needed is None else needed)


def flattening(tolerance: float, precision: int) -> float:
    """The library's tolerance for ``--tolerance E`` written at ``P`` decimals.

    ``E - r`` while ``r <= E / 2``, so the written polyline is within ``E``;
    else ``E / 2`` (see :func:`coarse_rounding`).

    >>> flattening(1e-3, 5), flattening(1e-3, 2)
    (0.0009929289321881345, 0.0005)
    """
    r = rounding(precision)
    return tolerance - r if r <= tolerance / 2 else tolerance / 2


def coarse_rounding(given: int | None, how: tuple[str, float]) -> str | None:
    """The warning for a ``--precision`` too coarse to keep ``--tolerance``, else None.

    >>> coarse_rounding(2, ("tolerance", 0.01))[:60]
    'warning: --precision 2 moves points by up to 0.00707, more t'
    >>> coarse_rounding(3, ("tolerance", 0.01)) is None, coarse_rounding(None, ("tolerance", 1))
    (True, None)
    """
    kind, value = how
    if given is None or kind != "tolerance" or rounding(given) <= value / 2:
        return None
    r = rounding(given)
    return (
        f"warning: --precision {given} moves points by up to {r:.3g}, more than half of "
        f"--tolerance {value:g}: the written polyline may be {value / 2 + r:.3g} from the curve"
    )


def fitted(tolerance: float) -> float:
    """The library's tolerance for ``--simplify TOL``: ``TOL`` less the rounding's share,
    so that every input point is within ``TOL`` of the curve as written.

    >>> fitted(1.0)
    0.99
    """
    return tolerance * (1.0 - 1.0 / SHARE["simplify"])


def coarse_for_simplify(given: int | None, tolerance: float | None) -> str | None:
    """The warning for a ``--precision`` that rounds the curve by more than ``--simplify``'s
    share of its tolerance, else None.

    >>> coarse_for_simplify(1, 0.5)[:58]
    'warning: --precision 1 moves the curve by up to 0.0707, mo'
    >>> coarse_for_simplify(4, 0.5) is None, coarse_for_simplify(None, 0.5)
    (True, None)
    """
    share = SHARE["simplify"]
    if given is None or tolerance is None or rounding(given) <= tolerance / share:
        return None
    r = rounding(given)
    return (
        f"warning: --precision {given} moves the curve by up to {r:.3g}, more than the "
        f"{tolerance / share:.3g} that --simplify {tolerance:g} leaves it: input points may be "
        f"{tolerance * (1 - 1 / share) + r:.3g} from the curve as written"
    )


def precision_advice(precision: int) -> str:
    """What to do when ``precision`` decimals cannot show a drawing.

    >>> precision_advice(3), precision_advice(MAX_PRECISION)
    ('raise --precision', 'scale the input')
    """
    return "raise --precision" if precision < MAX_PRECISION else "scale the input"
