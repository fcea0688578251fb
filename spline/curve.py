"""``build``: points to a :class:`Curve` of cubic Bezier segments.

Notation: ``p`` points ``(n, 2)``, ``d`` chords, ``h`` chord lengths, ``m``
tangents, ``t`` tension.  Data flows one way: points -> base tangent pairs
(:mod:`spline.tangents`) -> magnitudes (:mod:`spline.bias`) -> tension ->
segments (:mod:`spline.hermite`).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, replace
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import bias as _bias
from .errors import SplineError
from .hermite import hermite_to_bezier
from .points import Array, per_point, per_point_vectors, prepare_points
from .tangents import HEURISTICS, base_pairs

ENDS = ("parabola", "paper")
DEFAULT_TENSION = {"natural": 2.0, "none": 1.0, "manual": 1.0}


@dataclass(frozen=True, eq=False)
class Curve:
    """A built curve.  ``segments`` ``(k, 4, 2)`` is all that drawing needs.

    Attributes
    ----------
    points : (n, 2) array
        The points used, after dropping the closing and repeated points.
    index : (n,) int array
        The input index of each point used.
    closed : bool
    segments : (k, 4, 2) array
        ``[p_i, p_i + m_i/3, p_j - m'_j/3, p_j]``; segment ``i`` leaves
        ``points[start[i]]``.
    start : (k,) int array
        Index in ``points`` of each segment's first point.
    tension : (n,) array
        Tension per point (it scales both tangents at that point).
    directions : (k, 2, 2) array
        Unit directions of the tangents leaving and arriving.
    case, kind : (k,) int8 arrays
        Natural-bias case (0 degenerate, 1 i, 2 ii, 3 iii) and degenerate kind
        (codes of :data:`spline.bias.KINDS`), whatever the bias mode.
    natural : (k, 2) array
        Natural magnitudes ``a0``, ``a1`` before tension.
    xy : (k, 2) array
        The natural ``x``, ``y`` (``a = x |m|``); NaN where the tangent is zero.
    """

    points: Array
    index: NDArray[np.intp]
    closed: bool
    segments: Array
    start: NDArray[np.intp]
    tension: Array
    directions: Array
    case: NDArray[np.int8]
    kind: NDArray[np.int8]
    natural: Array
    xy: Array
    mode: str
    heuristic: str
    dropped: tuple[int, ...] = ()
    """Input indices of the points dropped (repeats, a closed curve's closing duplicate)."""

    @property
    def end(self) -> NDArray[np.intp]:
        """Index in ``points`` of each segment's last point."""
        return (self.start + 1) % len(self.points)

    @property
    def quadratic(self) -> NDArray[np.bool_]:
        """Segments that are exactly quadratic: natural case i at tension 2 at both ends."""
        t = self.tension
        mask: NDArray[np.bool_] = (
            (self.mode == "natural")
            & (self.case == 1)
            & (t[self.start] == 2.0)
            & (t[self.end] == 2.0)
        )
        return mask

    @property
    def apex(self) -> Array:
        """Apex ``(k, 2)`` of each case i segment's tangent triangle (NaN elsewhere).

        It is the control point of the quadratic segments (:attr:`quadratic`).
        """
        p0 = self.points[self.start]
        a: Array = p0 + self.natural[:, :1] * self.directions[:, 0]
        a[self.case != 1] = np.nan
        return a


def _choice(value: object, name: str, allowed: tuple[str, ...]) -> str:
    if not isinstance(value, str) or value not in allowed:
        raise SplineError(f"`{name}` must be one of {', '.join(allowed)}; got {value!r}")
    return value


def _segment_starts(n: int, closed: bool, ends: str) -> NDArray[np.intp]:
    if closed:
        return np.arange(n)
    if ends == "paper":
        if n < 4:
            raise SplineError(f"`ends='paper'` needs at least 4 distinct points, got {n}")
        return np.arange(1, n - 2)
    return np.arange(n - 1)


def _ends(n: int, closed: bool, ends: str) -> tuple[Callable[[Any], Any], Callable[[Any], Any]]:
    """Per-point values at each segment's first and last point, as slices (no copies)."""
    if closed:
        return (lambda a: a), (lambda a: np.roll(a, -1, axis=0))
    if ends == "paper":
        return (lambda a: a[1 : n - 2]), (lambda a: a[2 : n - 1])
    return (lambda a: a[:-1]), (lambda a: a[1:])


def build(
    points: ArrayLike,
    *,
    closed: bool = False,
    tangents: str = "catmull-rom",
    bias: str = "natural",
    tension: ArrayLike | None = None,
    bias_value: ArrayLike = 0.0,
    ends: str = "parabola",
    given_tangents: ArrayLike | None = None,
) -> Curve:
    """Build a cardinal spline with natural, no or manual bias.

    Parameters
    ----------
    points : (n, 2) array_like
        The points to interpolate, in order.  A closed curve's closing duplicate
        and repeated consecutive points are dropped (see ``Curve.index``).
    closed : bool
        Periodic curve of ``n`` segments, the last back to the first point.
    tangents : {'catmull-rom', 'centripetal', 'chordal', 'bisector', 'given'}
        The heuristic for the tangent directions.
    bias : {'natural', 'none', 'manual'}
        How the magnitudes are set.
    tension : float or (n,) array_like, optional
        ``t >= 0``; per point, it scales both tangents at the point.  Default:
        2 for ``natural`` (each segment of a circle's points is then a parabola
        through the apex), 1 for ``none`` and ``manual``.
    bias_value : float or (n,) array_like
        ``manual`` only: ``b`` in (-1, 1); entry ``i`` is the segment leaving
        point ``i``.  ``|m_i| = t (1 + b) h``, ``|m'_j| = t (1 - b) h``.
    ends : {'parabola', 'paper'}
        Open curves: ``parabola`` interpolates every point; ``paper`` runs from
        the second point to the second to last (``n - 3`` segments).
    given_tangents : (n, 2) array_like, optional
        The tangent at every point, for ``tangents='given'``.

    Examples
    --------
    >>> c = build([[0, 0], [1, 1], [2, 0]], tension=2)
    >>> c.segments.shape
    (2, 4, 2)
    >>> c.segments[0, 3].tolist()
    [1.0, 1.0]
    """
    if not isinstance(closed, bool | np.bool_):
        raise SplineError(f"`closed` must be a bool, got {closed!r}")
    closed = bool(closed)
    heuristic = _choice(tangents, "tangents", HEURISTICS)
    mode = _choice(bias, "bias", _bias.MODES)
    ends = _choice(ends, "ends", ENDS)
    prep = prepare_points(points, closed)
    p = prep.p
    t = per_point(DEFAULT_TENSION[mode] if tension is None else tension, "tension", prep)
    if (t < 0).any():
        i = int(np.argmax(t < 0))
        raise SplineError(
            f"`tension` must be >= 0, got {float(t[i])!r} at point {int(prep.index[i])}"
        )
    b = per_point(bias_value, "bias_value", prep)
    if (np.abs(b) >= 1).any():
        i = int(np.argmax(np.abs(b) >= 1))
        raise SplineError(
            f"`bias_value` must be in (-1, 1), got {float(b[i])!r} at point {int(prep.index[i])}"
        )
    m = None
    if heuristic == "given":
        if given_tangents is None:
            raise SplineError("`given_tangents` is required with tangents='given', got None")
        m = per_point_vectors(given_tangents, "given_tangents", prep)
    elif given_tangents is not None:
        raise SplineError(f"`given_tangents` needs tangents='given', got tangents={heuristic!r}")
    curve = _assemble(p, prep.index, closed, heuristic, mode, ends, t, b, m)
    kept = np.zeros(prep.n_input, dtype=bool)
    kept[prep.index] = True
    return replace(curve, dropped=tuple(int(i) for i in np.flatnonzero(~kept)))


def _assemble(
    p: Array,
    index: NDArray[np.intp],
    closed: bool,
    heuristic: str,
    mode: str,
    ends: str,
    t: Array,
    b: Array,
    m: Array | None,
) -> Curve:
    """The kernel after the door: everything here is validated."""
    start = _segment_starts(len(p), closed, ends)
    pairs = base_pairs(p, closed, heuristic, m)
    if not closed and ends == "paper":
        pairs = pairs[1:-1]
    first, last = _ends(len(p), closed, ends)
    p0, p1 = first(p), last(p)
    d = p1 - p0
    m0, m1 = pairs[:, 0], pairs[:, 1]
    nat = _bias.natural(d, m0, m1)
    a0, a1 = _bias.magnitudes(mode, d, m0, m1, nat, first(b))
    k0 = (first(t) * a0)[:, None]
    k1 = (last(t) * a1)[:, None]
    segments = hermite_to_bezier(p0, p1, k0 * nat.e0, k1 * nat.e1)
    return Curve(
        points=p,
        index=index,
        closed=closed,
        segments=segments,
        start=start,
        tension=t,
        directions=np.stack([nat.e0, nat.e1], axis=1),
        case=nat.case,
        kind=nat.kind,
        natural=np.stack([nat.a0, nat.a1], axis=1),
        xy=np.stack([nat.x, nat.y], axis=1),
        mode=mode,
        heuristic=heuristic,
    )
