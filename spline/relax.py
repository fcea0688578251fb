"""Local tension relief: a simple polygon gives a simple curve (``keep_simple``).

Notation: ``p`` points ``(n, 2)``, ``t`` tension per point, ``s`` segment
parameter, ``E`` the curve's extent (its bounding box diagonal), ``f`` the
relief factor.

Tension ``t_i`` scales both tangents at point ``i`` and nothing else, so it
moves only the two segments meeting there, and at ``t = 0`` every segment is
its chord: the curve is the control polygon.  A round finds the crossings of
the curve (:func:`spline.analysis.crossings.self_intersections`, on the exact
segments, with :func:`spline.report.report`'s flattening tolerance, so that
"simple" means what the report says) and multiplies the tension at both end
points of every segment through a crossing by ``f``, all crossings of the
round together (the result depends on the geometry, not on the order of the
crossings).  Only the first round searches the whole curve: later rounds
search again only the pairs with a segment that the round changed
(:func:`spline.analysis.crossings.search_again`, which gives the whole search's
answer), and when a round finds the curve simple a whole search confirms it.
After ``max_rounds`` such rounds, each further round sets the
points involved to 0: every round then adds a point at tension 0 or stops
(a crossing between chords alone, which a simple polygon does not have), so
the loop ends after at most ``n`` more rounds.  Points never involved keep
the requested tension exactly.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from .analysis.crossings import Search, polygon_simple, search, search_again
from .analysis.inflection import reversals
from .builder.curve import Curve, build
from .errors import SplineError
from .points import Array, Index, offsets_of, positive
from .report import crossing_tolerance, frame


@dataclass(frozen=True, eq=False)
class Relaxed:
    """The result of :func:`keep_simple`.

    Attributes
    ----------
    curve : Curve
        The relaxed curve (the curve as requested when ``polygon_simple`` is False).
    tension : (n_input,) array
        The tension per input point (a dropped point carries its kept copy's):
        ``build(points, tension=tension, ...)`` rebuilds ``curve`` exactly.
    requested : (n_input,) array
        The tension asked for, per input point.
    relaxed : (r,) int array
        Input indices of the points whose tension was lowered, ascending.
    rounds : int
        Rounds of relief (0 when the requested curve was already simple).
    polygon_simple : bool
        Whether the input polygon (or polyline) is simple; if not, nothing was done.
    simple : bool
        Whether ``curve`` is simple (as :func:`spline.report.report` says).
    """

    curve: Curve
    tension: Array
    requested: Array
    relaxed: Index
    rounds: int
    polygon_simple: bool
    simple: bool


def _involved(
    curve: Curve, tolerance: float | None, last: Search | None
) -> tuple[bool, Index, Search]:
    """Whether the curve is simple, the points of the segments through its crossings, and
    the search (``last``, if given, is the previous round's: only what changed is searched)."""
    seg = curve.segments
    f = frame(seg)
    tol = crossing_tolerance(seg, f.extent) if tolerance is None else tolerance
    if last is None:
        done = search(seg, curve.closed, tol, f.extent, shape=f.shape)
    else:
        done = search_again(last, seg, tol, f.extent, shape=f.shape)
    found = done.crossings
    if len(found.point) == 0 and not found.overlap:
        return True, np.zeros(0, dtype=np.intp), done
    segments = np.concatenate([found.first, found.second, np.flatnonzero(reversals(f.shape))])
    if len(segments) == 0:  # an overlap nothing locates: relieve everything
        return False, np.arange(len(curve.points)), done
    ends = np.concatenate([curve.start[segments], curve.end[segments]])
    return False, np.unique(ends), done


def _per_input(curve: Curve, t: Array, n_input: int) -> Array:
    """Tension per input point: kept points their own, dropped ones their kept copy's."""
    owner = np.searchsorted(curve.index, np.arange(n_input), side="right") - 1
    if curve.closed:  # the closing run after the last kept point copies point 0
        owner[np.arange(n_input) > curve.index[-1]] = 0
    out: Array = t[np.maximum(owner, 0)]
    return out


def settled(curves: Sequence[Curve]) -> list[Relaxed | None]:
    """For each curve built as requested, :func:`keep_simple`'s result when it has nothing
    to relax (its polygon is not simple, or the curve is simple as it is), else None: for a
    set, in one polygon test and one crossing search over all of them
    (:func:`spline.analysis.crossings.search_set`, with the tolerance
    :func:`keep_simple` takes, :func:`spline.report.report`'s), so that only the curves
    that cross themselves are relaxed one by one.  A layer of 10,000 polygons, all but
    a few simple once smoothed, cost 10,000 searches of their own.  A curve that
    :func:`spline.report.reports` reports alone (no extent: a point) gets None.

    >>> c = [[1, 0.1], [-0.53, 0.85], [-0.53, -0.85], [1, -0.1],  # keep_simple's thin C
    ...      [0.7, -0.07], [-0.37, -0.59], [-0.37, 0.59], [0.7, 0.07]]
    >>> done = settled([build([[0, 0], [2, 0], [2, 2], [0, 2]], closed=True),
    ...                 build(c, closed=True, bound=None)])
    >>> done[0].simple, done[0].rounds, done[1]
    (True, 0, None)
    """
    from .analysis.crossings import polygons_simple, search_set
    from .report import set_frame

    out: list[Relaxed | None] = [None] * len(curves)
    if not curves:
        return out
    shut = [c.closed for c in curves]
    plain = polygons_simple([c.points for c in curves], shut)
    frame = set_frame(curves)
    asked = np.flatnonzero(plain & ~frame.alone)
    simple = np.zeros(len(curves), dtype=bool)
    if len(asked):
        sub = [curves[c] for c in asked.tolist()]
        offsets = offsets_of([len(c.segments) for c in sub])
        segments = np.concatenate([c.segments for c in sub])
        found = search_set(segments, offsets, np.array(shut)[asked], frame.tolerance[asked],
                           frame.extent[asked])  # fmt: skip
        counts = np.diff(found.offsets)
        simple[asked] = (counts == 0) & ~found.overlap
    for c, curve in enumerate(curves):
        if frame.alone[c] or (plain[c] and not simple[c]):
            continue
        requested = _per_input(curve, curve.tension, len(curve.index) + len(curve.dropped))
        none = np.zeros(0, np.intp)
        out[c] = Relaxed(curve, requested, requested, none, 0, bool(plain[c]), bool(simple[c]))
    return out


def _check_settings(tolerance: object, max_rounds: object, factor: object) -> None:
    if tolerance is not None:
        positive(tolerance, "tolerance")
    if isinstance(max_rounds, bool) or not isinstance(max_rounds, int) or max_rounds < 0:
        raise SplineError(f"`max_rounds` must be an int >= 0, got {max_rounds!r}")
    if not (isinstance(factor, int | float) and 0 <= factor < 1):
        raise SplineError(f"`factor` must be a number in [0, 1), got {factor!r}")


def keep_simple(
    points: ArrayLike,
    *,
    closed: bool = False,
    tolerance: float | None = None,
    max_rounds: int = 40,
    factor: float = 0.7,
    **build_kwargs: Any,
) -> Relaxed:
    """The curve of :func:`spline.build`, with the tension lowered where it crosses itself.

    Each round ``t_i <- f t_i`` at both end points of every segment through a
    crossing; after ``max_rounds`` rounds ``t_i <- 0`` there (module notes).
    ``t = 0`` gives the control polygon, so a simple polygon ends simple.

    Parameters
    ----------
    points : (n, 2) array_like
        As for :func:`spline.build`.
    closed : bool
        As for :func:`spline.build`.
    tolerance : float, optional
        Flattening tolerance of the crossing search (default: the report's,
        ``1e-6 E`` of each round's curve).
    max_rounds : int
        Rounds of multiplying by ``factor`` before the points go to 0.
    factor : float
        ``f`` in [0, 1).
    **build_kwargs
        ``tension`` (scalar or per point), ``tangents``, ``bias``, ... of :func:`spline.build`.

    Examples
    --------
    >>> from spline.report import report
    >>> c = [[1, 0.1], [-0.53, 0.85], [-0.53, -0.85], [1, -0.1],  # a thin C, almost closed
    ...      [0.7, -0.07], [-0.37, -0.59], [-0.37, 0.59], [0.7, 0.07]]
    >>> report(build(c, closed=True, bound=None)).simple
    False
    >>> r = keep_simple(c, closed=True, bound=None)  # the paper's unbounded rule
    >>> r.simple, report(r.curve).simple, r.relaxed.tolist(), r.rounds
    (True, True, [0, 3, 4, 7], 2)
    >>> r.tension.round(12).tolist()  # 2 * 0.7 * 0.7 at the tips of the C
    [0.98, 2.0, 2.0, 0.98, 0.98, 2.0, 2.0, 0.98]
    """
    _check_settings(tolerance, max_rounds, factor)
    curve = build(points, closed=closed, **build_kwargs)
    n_input = len(curve.index) + len(curve.dropped)
    requested = _per_input(curve, curve.tension, n_input)
    if not polygon_simple(curve.points, closed):
        return Relaxed(curve, requested, requested, np.zeros(0, np.intp), 0, False, False)
    kwargs = {key: value for key, value in build_kwargs.items() if key != "tension"}
    t = curve.tension.copy()
    simple, hit, last = _involved(curve, tolerance, None)
    rounds = 0
    while not simple:
        scale = factor if rounds < max_rounds else 0.0
        if not (t[hit] > 0).any():
            break  # chords alone cross: rounding at a near touch of the polygon
        t[hit] *= scale
        rounds += 1
        curve = build(points, closed=closed, tension=_per_input(curve, t, n_input), **kwargs)
        simple, hit, last = _involved(curve, tolerance, last)
        if simple:  # confirmed by a whole search (the local one gives the same answer)
            simple, hit, last = _involved(curve, tolerance, None)
    tension = _per_input(curve, curve.tension, n_input)
    lowered = curve.index[curve.tension < requested[curve.index]]
    return Relaxed(curve, tension, requested, lowered, rounds, True, simple)
