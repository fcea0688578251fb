"""``build``: points to a :class:`Curve` of cubic Bezier segments.

Notation: ``p`` points ``(n, 2)``, ``d`` chords, ``h`` chord lengths, ``m``
tangents, ``t`` tension.  Data flows one way: points -> base tangent pairs
(:mod:`spline.builder.tangents`) -> magnitudes (:mod:`spline.builder.bias`) -> tension ->
segments (:mod:`spline.builder.hermite`).
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import SplineError
from ..points import Array, Prepared, per_point, per_point_vectors, positive, prepare_points
from . import bias as _bias
from .blocks import Tangents, base_tangents, each, solved
from .hermite import bezier_into
from .natural import natural_records
from .tangents import HEURISTICS

ENDS = ("parabola", "paper")
DEFAULT_TENSION = {"natural": 2.0, "none": 1.0, "manual": 1.0}
DEFAULT_BOUND = 2.0
"""Natural magnitudes are at most ``2 |C|`` before tension.  With control points
``p0 + u``, ``p1 + v`` a segment is ``L(s) + 3 s (1 - s) ((1 - s) u + s v)``,
``L(s)`` a point of its chord, so it strays at most ``3/4 max(|u|, |v|)``
from the chord: at most ``t B |C| / 4``, which is ``|C|`` at the default
tension 2."""


@dataclass(eq=False)
class Drawing:
    """The build's cheap by-products: the cases, quadratic segments and their apexes."""

    case: NDArray[np.int8]
    """``(k,)``: the natural-bias case, 0 degenerate, 1 i, 2 ii, 3 iii."""
    quadratic: NDArray[np.bool_]
    """``(k,)``: natural case i at tension 2 at both ends (exactly a parabola)."""
    apex: Array
    """``(k, 2)``: the apex of each case i segment's tangent triangle, NaN elsewhere."""
    scale: Array
    """``(k,)``: the factor the bound put on both magnitudes, 1 where it did nothing."""

    @property
    def bounded(self) -> NDArray[np.bool_]:
        """``(k,)``: the segments whose magnitudes the bound scaled down."""
        out: NDArray[np.bool_] = self.scale < 1.0
        return out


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
    mode, heuristic, ends : str
        The ``build`` keywords used.
    bound : float or None
        The natural bias's bound (None: unbounded, or a mode it does not apply to).
    dropped : tuple of int
        Input indices of the points dropped (repeats, a closed curve's closing
        duplicate).
    given : (n, 2) array or None
        The given tangents at the points used (``tangents='given'``).
    drawing : Drawing
        The build's cheap by-products: the natural-bias ``case`` of every
        segment (0 degenerate, 1 i, 2 ii, 3 iii, whatever the bias mode),
        the ``quadratic`` mask and the ``apex`` of the case i segments, and
        the bound's ``scale`` (also as :attr:`case`, :attr:`quadratic`,
        :attr:`apex`, :attr:`bounded`).

    The natural-bias records below are :func:`spline.builder.natural.natural_records`
    of the curve, a second solve made on first use and kept (the drawing
    commands never need them, and they would double the build's time and
    memory), from the points and the tangents, whatever the bias mode:

    directions : (k, 2, 2) array
        Unit directions of the tangents leaving and arriving.
    kind : (k,) int8 array
        Degenerate kind (codes of :data:`spline.builder.bias.KINDS`).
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
    mode: str
    heuristic: str
    drawing: Drawing
    dropped: tuple[int, ...] = ()
    ends: str = "parabola"
    given: Array | None = field(default=None, repr=False)
    bound: float | None = None

    @classmethod
    def of_set(cls, **fields: Any) -> Curve:
        """A curve of every field, as the set builder has made them: without the frozen
        ``__init__``'s ``object.__setattr__`` per field, most of a small curve's cost.
        ``_set`` (the set's :class:`~spline.builder.natural.SetSolve` and the curve's
        number in it) is where its natural records come from."""
        curve = object.__new__(cls)
        curve.__dict__.update(fields)
        return curve

    @property
    def directions(self) -> Array:
        """Unit directions ``(k, 2, 2)`` of the tangents leaving and arriving."""
        return natural_records(self).directions

    @property
    def case(self) -> NDArray[np.int8]:
        """Natural-bias case per segment: 0 degenerate, 1 i, 2 ii, 3 iii."""
        return self.drawing.case

    @property
    def kind(self) -> NDArray[np.int8]:
        """Degenerate kind per segment (codes of :data:`spline.builder.bias.KINDS`)."""
        return natural_records(self).kind

    @property
    def natural(self) -> Array:
        """Natural magnitudes ``(k, 2)``, ``a0`` and ``a1``, before tension."""
        return natural_records(self).natural

    @property
    def xy(self) -> Array:
        """The natural ``x``, ``y`` ``(k, 2)`` (``a = x |m|``); NaN where ``m`` is zero."""
        return natural_records(self).xy

    @property
    def end(self) -> NDArray[np.intp]:
        """Index in ``points`` of each segment's last point."""
        return (self.start + 1) % len(self.points)

    @property
    def quadratic(self) -> NDArray[np.bool_]:
        """Segments that are exactly quadratic: natural case i at tension 2 at both ends."""
        return self.drawing.quadratic

    @property
    def bounded(self) -> NDArray[np.bool_]:
        """Segments whose natural magnitudes the bound scaled down (``build(bound=...)``)."""
        return self.drawing.bounded

    @property
    def apex(self) -> Array:
        """Apex ``(k, 2)`` of each case i segment's tangent triangle (NaN elsewhere).

        It is the control point of the quadratic segments (:attr:`quadratic`).
        """
        return self.drawing.apex


_ONE = Prepared(np.zeros((1, 2)), np.zeros(1, dtype=np.intp), 1)  # checks a lone number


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
    bound: float | None = DEFAULT_BOUND,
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
    bound : float > 0 or None
        ``natural`` only: when the larger natural magnitude of a segment
        exceeds ``bound * |C|`` (before tension, ``C`` the chord), both are
        scaled down by the same factor: the directions stay, and the segment
        is drawn as at a lower tension on it alone (``Curve.bounded``).
        Default 2 (:data:`DEFAULT_BOUND`): at the default tension no segment
        strays farther from its chord than the chord's length.  None is the
        paper's unbounded rule.  ``none`` and ``manual`` are bounded by
        construction (``manual``: ``|m| < 2 t |C|``; ``none``: the heuristic's
        length, for Catmull-Rom half the sum of the two neighbouring chords),
        so the bound leaves them alone.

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
    # only manual bias reads the values: a number is checked as a number
    one = np.ndim(bias_value) == 0 and mode != "manual"
    b = per_point(bias_value, "bias_value", prep if not one else _ONE)
    if (np.abs(b) >= 1).any():
        i = int(np.argmax(np.abs(b) >= 1))
        raise SplineError(
            f"`bias_value` must be in (-1, 1), got {float(b[i])!r} at point {int(prep.index[i])}"
        )
    # checked whatever the mode, used by natural bias only
    bound = None if bound is None else positive(bound, "bound")
    if mode != "natural":
        bound = None
    m = None
    if heuristic == "given":
        if given_tangents is None:
            raise SplineError("`given_tangents` is required with tangents='given', got None")
        m = per_point_vectors(given_tangents, "given_tangents", prep)
    elif given_tangents is not None:
        raise SplineError(f"`given_tangents` needs tangents='given', got tangents={heuristic!r}")
    curve = _assemble(p, prep.index, closed, heuristic, mode, ends, t, b, m, bound)
    if len(prep.index) == prep.n_input:
        return curve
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
    bound: float | None = None,
) -> Curve:
    """The kernel after the door: everything here is validated."""
    start = _segment_starts(len(p), closed, ends)
    tg = base_tangents(p, closed, heuristic, ends, m)  # 1. the heuristic's tangents
    segments, drawing = kernel(p, tg, len(start), mode, t, b, bound)
    return Curve(
        points=p,
        index=index,
        closed=closed,
        segments=segments,
        start=start,
        tension=t,
        mode=mode,
        heuristic=heuristic,
        drawing=drawing,
        ends=ends,
        given=m,
        bound=bound,
    )


def kernel(
    p: Array, tg: Tangents, k: int, mode: str, t: Array, b: Array, bound: float | None
) -> tuple[Array, Drawing]:
    """Segments ``(k, 4, 2)`` and their :class:`Drawing` from the base tangents ``tg``
    (whose windows give each segment's per-point values): the natural solve, the bias
    mode's magnitudes, the bound, the tension and the Hermite step, a block at a time.
    One curve's build and a set's (:mod:`spline.builder.curveset`) share it."""
    segments = np.empty((k, 4, 2))
    drawing = Drawing(
        np.empty(k, dtype=np.int8), np.empty(k, dtype=bool), np.empty((k, 2)), np.ones(k)
    )
    # per point: a quadratic needs natural bias and tension 2 at both ends
    two = t == 2.0 if mode == "natural" else None
    first, last = tg.first, tg.last

    def one(lo: int, hi: int) -> None:
        q0, q1, r = solved(p, tg, lo, hi)  # 2. their directions, the natural solve
        apex = drawing.apex[lo:hi]
        # the natural a0 of case i is x: the apex p0 + x e0, as the records give
        # it; NaN elsewhere (x itself may be inf there)
        x = np.where(r.case_i, r.x, np.nan)
        apex[:, 0] = q0[:, 0] + x * r.e0x
        apex[:, 1] = q0[:, 1] + x * r.e0y
        drawing.case[lo:hi] = _bias.cases(r)
        quadratic = drawing.quadratic[lo:hi]
        if mode == "natural":
            np.logical_and(r.case_i, first(two, lo, hi), out=quadratic)
            quadratic &= last(two, lo, hi)
        else:
            quadratic[:] = False
        # 3. the magnitudes of the bias mode, bounded
        a0, a1 = _bias.mode_magnitudes(mode, r, first(b, lo, hi) if mode == "manual" else b)
        if bound is not None:
            scale = drawing.scale[lo:hi]
            over = _bias.bounded(a0, a1, r.h, bound, scale)
            if over.any():
                a0, a1 = a0 * scale, a1 * scale
                quadratic &= ~over  # no longer the parabola through the apex
        t0, t1 = first(t, lo, hi), last(t, lo, hi)  # 4. tension
        k0, k1 = t0 * a0, t1 * a1
        m0, m1 = (k0 * r.e0x, k0 * r.e0y), (k1 * r.e1x, k1 * r.e1y)
        bezier_into(segments[lo:hi], q0, q1, m0, m1)  # 5. Hermite to Bezier

    each(k, one)
    return segments, drawing
