"""Curves that keep out of each other: tension relief across a set (``keep_apart``).

Notation: ``p`` points ``(n, 2)`` per curve, ``t`` tension per point, ``f``
the relief factor, ``E`` the set's extent (the diagonal of the union of the
curves' boxes).

The arrangement to keep is the input's: two polylines that do not meet give
curves that do not meet, and a curve whose first point lies inside another
closed polyline lies inside its curve (and outside when outside: an island
the smoothed coast would swallow whole stays out).  Pairs whose polylines
already cross or touch are left as they are (a shared border, a hole and the
country that fills it).

Each curve is first made simple on its own (:func:`spline.relax.keep_simple`).
Then a round finds the pairs that break the arrangement
(:func:`spline.report.between`, at one tolerance for every round, and the
containment of each curve's first point, which every curve passes through at
any tension) and multiplies by ``f`` the tension at both end points of every
segment through a crossing, and of the segment of a swallowing curve nearest
the point it swallowed that has tension left at an end (one whose lune, between it
and its chord, holds the point, when one does).  After ``max_rounds``
rounds the points go to 0: at ``t = 0`` every curve is its polyline, which
keeps the arrangement, so the loop ends.  A curve lowered by the set is made
simple on its own again (a lower tension can, rarely, make a curve cross
itself), and the rounds go on until neither changes anything, at most
:data:`PASSES` times (a curve made simple on its own in the last pass is not
checked against the set again).
Points never involved keep their tension.

The first round of a pass searches the whole set; the next ones only the
curves about those the round before changed, and keep the rest of its answer
(:func:`_met`, :func:`_held`: the same answers, bit for bit).  3,000 polygons
with a hole each, a few of them relaxed: ``sample --keep-simple`` 43 s to 9 s.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from .analysis.crossings.between import Between, inside, lunes_holding, meeting
from .builder.curve import Curve, build
from .errors import SplineError
from .points import Array
from .relax import Relaxed, _check_settings, _per_input, keep_simple
from .report import set_tolerance

PASSES = 6  # set rounds, then each curve on its own again, at most this many times


def _rings(curves: Sequence[Curve | None], tol: float) -> list[Array | None]:
    """The flattening within ``tol`` of each closed curve (None for the rest, and for None)."""
    from .analysis.crossings.outline import outline_each

    closed = [c for c in curves if c is not None and c.closed]
    flat = iter(outline_each([c.segments for c in closed], tol))
    return [next(flat) if c is not None and c.closed else None for c in curves]


Pairs = dict[tuple[int, int], Between]


def _met(curves: Sequence[Curve], tol: float, dirty: set[int] | None, before: Pairs,
         size_before: float) -> tuple[Pairs, float]:  # fmt: skip
    """:func:`spline.report.between` of the set by pair, and the set's extent.  With ``dirty``
    (the curves changed since ``before`` was found, at extent ``size_before``) and the
    extent unchanged, only the curves about a changed one are searched, and only their
    pairs with a changed curve taken: a pair's answer depends on its two curves, the
    tolerance and the set's extent alone, so the rest is ``before``'s (10,000 polygons:
    a round searched them all for a few that changed)."""
    from .analysis.crossings.between import between as search
    from .report import curve_boxes, union_extent

    boxes = curve_boxes(curves)
    size = union_extent(boxes)
    if dirty is None or size != size_before:
        found = search([c.segments for c in curves], tol, size)
        return {(f.first, f.second): f for f in found}, size
    if not dirty:
        return before, size
    grow = 16.0 * tol  # beyond the reach of any pair (at most 2 tol) and the flattenings'
    lo, hi = boxes[:, :2] - grow, boxes[:, 2:] + grow
    changed = np.array(sorted(dirty), dtype=np.intp)
    near = np.zeros(len(curves), dtype=bool)
    near[changed] = True
    for c in changed.tolist():  # the curves whose grown box meets a changed one's
        near |= np.all((lo <= hi[c]) & (hi >= lo[c]), axis=1)
    members = np.flatnonzero(near)
    out = {k: f for k, f in before.items() if k[0] not in dirty and k[1] not in dirty}
    for f in search([curves[j].segments for j in members.tolist()], tol, size):
        a, b = int(members[f.first]), int(members[f.second])
        if a in dirty or b in dirty:
            out[(a, b)] = f._replace(first=a, second=b)
    return out, size


def _held(curves: Sequence[Curve], tol: float, probes: Array, dirty: set[int] | None,
          before: set[tuple[int, int]]) -> set[tuple[int, int]]:  # fmt: skip
    """:func:`.analysis.crossings.between.inside` of every ring and probe; with ``dirty``, only
    the changed rings are flattened and asked, the rest are ``before``'s (a probe is its
    curve's first point, which no tension moves)."""
    if dirty is None:
        return inside(_rings(curves, tol), probes)
    asked = [c if j in dirty else None for j, c in enumerate(curves)]
    kept = {(a, j) for a, j in before if a not in dirty}
    return kept | inside(_rings(asked, tol), probes)


def _nearest_segment(curve: Curve, q: Array, tension: Array) -> int:
    """The segment of ``curve`` to relax for a swallowed point ``q`` (``tension`` per point):
    of those with tension left at one of their ends, one whose lune (between it and its
    chord) holds ``q``, the nearest such by the exact distance; else the nearest with
    tension left.

    The nearest segment by its control points may be straight already, its ends at
    tension 0, while the bulge of a neighbour holds ``q``: relaxing it changes nothing,
    and the rounds stopped there with an island inside the coast.  Each round now lowers
    a tension that is left, where the bulge is, and at tension 0 everywhere the curve is
    its polyline, which does not hold ``q``."""
    from .nearest import distances

    k = len(curve.segments)
    d, _ = distances(curve.segments, np.broadcast_to(np.asarray(q, dtype=np.float64), (k, 2)))
    live = (tension[curve.start] > 0) | (tension[curve.end] > 0)
    for pick in (live & lunes_holding(curve.segments, q), live):
        if pick.any():
            return int(np.argmin(np.where(pick, d, np.inf)))
    return int(np.argmin(d))


def keep_apart(
    points: Sequence[ArrayLike],
    *,
    closed: bool | Sequence[bool] = False,
    per_curve: Sequence[dict[str, Any]] | None = None,
    relaxed: Sequence[Relaxed] | None = None,
    fixed: Sequence[bool] | None = None,
    tolerance: float | None = None,
    max_rounds: int = 40,
    factor: float = 0.7,
    **build_kwargs: Any,
) -> list[Relaxed]:
    """Each curve of :func:`spline.build`, simple, and the set keeping its inputs' arrangement.

    Parameters
    ----------
    points : sequence of (n, 2) array_like
        One polyline per curve.
    closed : bool or sequence of bool
        As for :func:`spline.build`, for all curves or per curve.
    per_curve : sequence of dict, optional
        Further :func:`spline.build` keywords per curve (a tension per point, ...).
    relaxed : sequence of Relaxed, optional
        Each curve's :func:`spline.relax.keep_simple` when already done.
    fixed : sequence of bool, optional
        Curves that are kept as they are (obstacles only).
    tolerance : float, optional
        Flattening tolerance of the searches (default: :func:`spline.report.set_tolerance`).
    max_rounds, factor : int, float
        As for :func:`spline.relax.keep_simple`.
    **build_kwargs
        :func:`spline.build` keywords for every curve.

    Returns
    -------
    list of Relaxed
        One per curve; ``tension``, ``relaxed`` and ``rounds`` count the set's relief too.

    Examples
    --------
    >>> from spline.report import between
    >>> coast = [[0, 0], [4, 0], [4, 1], [2, 1.2], [0, 1]]
    >>> island = [[1.6, 1.3], [2.4, 1.3], [2, 1.7]]
    >>> plain = [build(coast, closed=True), build(island, closed=True)]
    >>> len(between(plain))  # the smoothed coast reaches the island
    1
    >>> done = keep_apart([coast, island], closed=True)
    >>> between([r.curve for r in done]), [r.relaxed.tolist() for r in done]
    ([], [[2, 3, 4], [0, 1]])
    """
    _check_settings(tolerance, max_rounds, factor)
    m = len(points)
    shut = [bool(closed)] * m if isinstance(closed, bool) else [bool(c) for c in closed]
    extra = [dict(x) for x in per_curve] if per_curve is not None else [{} for _ in range(m)]
    frozen = [False] * m if fixed is None else [bool(x) for x in fixed]
    if not (len(shut) == len(extra) == len(frozen) == m):
        raise SplineError("`closed`, `per_curve` and `fixed` need one entry per curve")
    if relaxed is None:
        relaxed = [keep_simple(p, closed=c, tolerance=tolerance, max_rounds=max_rounds,
                               factor=factor, **build_kwargs, **x)
                   for p, c, x in zip(points, shut, extra, strict=True)]  # fmt: skip
    done = list(relaxed)
    if m < 2:
        return done
    requested = [r.requested for r in done]
    curves = [r.curve for r in done]
    tol = set_tolerance(curves) if tolerance is None else tolerance
    polylines = [c.points for c in curves]
    apart = meeting(polylines, shut)  # pairs that meet already: left alone
    probes = np.array([c.points[0] for c in curves])
    held = inside([p if c else None for p, c in zip(polylines, shut, strict=True)], probes)
    t = [c.tension.copy() for c in curves]
    rounds = [0] * m
    simple = [r.simple for r in done]
    kwargs = [{k: v for k, v in {**build_kwargs, **x}.items() if k != "tension"} for x in extra]
    n_input = [len(r.tension) for r in done]

    def rebuild(j: int) -> None:
        tension = _per_input(curves[j], t[j], n_input[j])
        curves[j] = build(points[j], closed=shut[j], tension=tension, **kwargs[j])

    for _ in range(PASSES):
        lowered = False
        dirty: set[int] | None = None  # a pass starts with every curve searched
        met: Pairs = {}
        now: set[tuple[int, int]] = set()
        size = 0.0
        for _ in range(10 * (max_rounds + max(map(len, t)))):
            hits: dict[int, set[int]] = {}
            met, size = _met(curves, tol, dirty, met, size)
            for f in met.values():
                if (f.first, f.second) not in apart:
                    hits.setdefault(f.first, set()).update(f.on_first.tolist())
                    hits.setdefault(f.second, set()).update(f.on_second.tolist())
            now = _held(curves, tol, probes, dirty, now)
            dirty = set()
            for a, j in now ^ held:
                if (min(a, j), max(a, j)) not in apart:
                    hits.setdefault(a, set()).add(_nearest_segment(curves[a], probes[j], t[a]))
            hits = {j: s for j, s in hits.items() if not frozen[j]}
            if not hits:
                break
            changed = False
            for j, segments in hits.items():
                at = np.array(sorted(segments), dtype=np.intp)
                ends = np.unique(np.concatenate([curves[j].start[at], curves[j].end[at]]))
                if not (t[j][ends] > 0).any():
                    continue
                t[j][ends] *= factor if rounds[j] < max_rounds else 0.0
                rounds[j] += 1
                rebuild(j)
                dirty.add(j)
                changed = lowered = True
            if not changed:
                break  # only points at tension 0 are involved: polylines within the tolerance
        if not lowered:
            break
        again = False
        for j in range(m):  # a curve the set lowered is made simple on its own again
            if rounds[j] and not frozen[j]:
                tension = _per_input(curves[j], t[j], n_input[j])
                own = keep_simple(points[j], closed=shut[j], tolerance=tolerance,
                                  max_rounds=max_rounds, factor=factor, tension=tension,
                                  **kwargs[j])  # fmt: skip
                if own.rounds:
                    again = True
                curves[j], t[j], simple[j] = own.curve, own.curve.tension.copy(), own.simple
        if not again:
            break
    out = []
    for j, r in enumerate(done):
        if not rounds[j]:
            out.append(r)
            continue
        c = curves[j]
        tension = _per_input(c, c.tension, n_input[j])
        lowered_points = c.index[c.tension < requested[j][c.index]]
        out.append(replace(r, curve=c, tension=tension, relaxed=lowered_points,
                           rounds=r.rounds + rounds[j], simple=simple[j]))  # fmt: skip
    return out
