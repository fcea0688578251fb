"""Simplified curves of a set, kept apart as their inputs are (``simplified_apart``).

Notation as in :mod:`spline.simplify`; ``j`` numbers the curves, a curve's
*kept polyline* is the polyline of its kept points.

:func:`spline.apart.keep_apart` keeps the arrangement of the polylines it is
given, and a simplified curve's polyline is its kept points'.  Douglas-Peucker
can cut across a neighbour (two kept polylines that meet where the inputs do
not) or around one (a kept ring that takes in an island its input leaves
out), and the set's tension relief can take a curve farther than the
tolerance from input points it stands for.  So the set goes round:

1. every kept edge that meets another curve's kept polyline, where the two
   inputs do not meet, gets the middle point of its span back; a curve's
   first point inside another's kept ring and not inside its input ring (or
   the other way round) gives that ring the middle point of its span nearest
   it.  A span without a point inside cannot be split: when no span can, the
   curves involved get every point back, whose polylines are the inputs; and
   a kept polygon that crosses itself (its input does not) gets points back
   in the crossing spans, as in :func:`spline.simplify.simplify`;
2. once the kept polylines are arranged as the inputs, ``keep_apart`` relaxes
   the set (each curve also made simple on its own, as ``keep_simple`` does);
3. every point is measured against its relaxed curve, on the Bezier segments,
   and every span with a point farther than the tolerance gets the middle of
   those points back, as :func:`spline.simplify.simplify` does;

and again from 1 until a round adds no point.  Kept points only grow, and with
every point kept a curve passes through all its points at any tension, so it
ends.  A curve that no round touched is returned as it came.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..analysis.crossings import polygon_simple
from ..analysis.crossings.between import inside, meeting, meeting_edges
from ..errors import SplineError
from ..points import Array, Index, Prepared, prepare_points
from . import Simplified, per_point_kwargs, result
from .refine import deviations, uncrossed
from .start import segment_distances, separated, spans, splits

Mask = NDArray[np.bool_]


def simplified_apart(
    points: Sequence[ArrayLike],
    found: Sequence[Simplified],
    *,
    closed: Sequence[bool],
    per_curve: Sequence[dict[str, Any]] | None = None,
    tolerance: float | None = None,
    max_rounds: int = 40,
    factor: float = 0.7,
    **build_kwargs: Any,
) -> list[Simplified]:
    """Each curve's :func:`~spline.simplify.simplify` (with ``keep_simple``), the set kept
    in its inputs' arrangement, every input point still within its tolerance.

    Parameters
    ----------
    points : sequence of (n_j, 2) array_like
        Every curve's input points.
    found : sequence of Simplified
        Each curve simplified alone (``simplify(points[j], ..., keep_simple=True)``).
    closed : sequence of bool
    per_curve : sequence of dict, optional
        :func:`spline.build` keywords per curve (per-point values per input point).
    tolerance, max_rounds, factor
        As for :func:`spline.apart.keep_apart` (``tolerance``: its searches').
    **build_kwargs
        :func:`spline.build` keywords for every curve.

    Examples
    --------
    >>> coast = np.array([[0, 0], [2, 0], [4, 0], [4, 1], [3, 1.05], [2, 1.1], [1, 1.05],
    ...                   [0, 1]])
    >>> island = np.array([[1.6, 1.2], [2.4, 1.2], [2, 1.6]])
    >>> from spline.simplify import simplify
    >>> alone = [simplify(p, 0.2, closed=True, keep_simple=True) for p in (coast, island)]
    >>> done = simplified_apart([coast, island], alone, closed=[True, True])
    >>> from spline.report import between
    >>> between([s.curve for s in done]), all(s.max_deviation <= 0.2 for s in done)
    ([], True)
    """
    m = len(points)
    extra = [dict(x) for x in per_curve] if per_curve is not None else [{} for _ in range(m)]
    shut = [bool(c) for c in closed]
    if not (len(found) == len(shut) == len(extra) == m):
        raise SplineError("`found`, `closed` and `per_curve` need one entry per curve")
    if m < 2:
        return list(found)  # nothing to keep apart
    from ..apart import keep_apart

    preps = [prepare_points(p, c) for p, c in zip(points, shut, strict=True)]
    keeps = [_kept(prep, f.kept) for prep, f in zip(preps, found, strict=True)]
    start = [k.copy() for k in keeps]
    per = [per_point_kwargs(prep, x) for prep, x in zip(preps, extra, strict=True)]
    scalar = [{k: v for k, v in x.items() if k not in p} for x, p in zip(extra, per, strict=True)]
    lines = [prep.p for prep in preps]
    apart = meeting(lines, shut)  # pairs whose inputs meet: left as they are
    probes = np.array([p[0] for p in lines])
    held = inside([p if c else None for p, c in zip(lines, shut, strict=True)], probes)
    simple = [polygon_simple(p, c) for p, c in zip(lines, shut, strict=True)]
    done: list[Any] = [None] * m
    devs: list[Array] = [np.zeros(0)] * m
    while True:
        if _arranged(lines, keeps, shut, apart, probes, held):
            continue  # points went back: the kept polylines again
        crossed = [j for j in range(m) if simple[j] and not polygon_simple(lines[j][keeps[j]],
                                                                           shut[j])]  # fmt: skip
        for j in crossed:  # points back where a kept polygon crosses itself, as simplify does
            keeps[j] = uncrossed(keeps[j], lines[j], shut[j])
        if crossed:
            continue
        kw = [{**s, **{k: v[keep] for k, v in p.items()}}
              for s, p, keep in zip(scalar, per, keeps, strict=True)]  # fmt: skip
        done = keep_apart([p[keep] for p, keep in zip(lines, keeps, strict=True)], closed=shut,
                          per_curve=kw, tolerance=tolerance, max_rounds=max_rounds,
                          factor=factor, **build_kwargs)  # fmt: skip
        grew = False
        for j in range(m):
            idx, span = spans(keeps[j])
            seg = done[j].curve.segments
            dev = deviations(seg, shut[j], lines[j], span, found[j].tolerance)
            dev[idx] = 0.0
            devs[j] = dev
            add = splits(dev, span, found[j].tolerance)
            if len(add):
                keeps[j][add] = True
                keeps[j] = separated(keeps[j], lines[j], shut[j])
                grew = True
        if not grew:
            break
    out = []
    for j in range(m):
        r = done[j]
        if (keeps[j] == start[j]).all() and not (r.tension < r.requested).any() and not r.rounds:
            out.append(found[j])  # nothing relaxed, nothing put back
            continue
        out.append(result(points[j], preps[j], shut[j], keeps[j], r.curve, r, devs[j],
                          found[j].tolerance, True))  # fmt: skip
    return out


def _kept(prep: Prepared, kept: Index) -> Mask:
    """The distinct points of input indices ``kept`` (an open curve's last: its last)."""
    keep = np.zeros(len(prep.p), dtype=bool)
    keep[np.searchsorted(prep.index, kept, side="right") - 1] = True
    return keep


def _arranged(
    lines: list[Array], keeps: list[Mask], closed: list[bool], apart: set[tuple[int, int]],
    probes: Array, held: set[tuple[int, int]],
) -> bool:  # fmt: skip
    """Step 1 of the module notes on ``keeps`` in place: whether points went back."""
    kept = [p[k] for p, k in zip(lines, keeps, strict=True)]
    wanted: dict[int, set[int]] = {}  # curve -> kept edges to split
    for a, e in meeting_edges(kept, closed, apart):
        wanted.setdefault(a, set()).add(e)
    rings = [q if c and len(q) >= 3 else None for q, c in zip(kept, closed, strict=True)]
    for a, j in inside(rings, probes) ^ held:
        if (min(a, j), max(a, j)) not in apart:
            wanted.setdefault(a, set()).add(_nearest_edge(kept[a], probes[j]))
    if not wanted:
        return False
    split = False
    for a, edges in wanted.items():
        keep, n = keeps[a], len(lines[a])
        idx = np.flatnonzero(keep)
        at = np.array(sorted(edges), dtype=np.intp)
        ends = np.append(idx[1:], n + idx[0] if closed[a] else idx[-1])[at]
        middle = (idx[at] + ends) // 2
        inner = middle > idx[at]
        keep[middle[inner] % n] = True
        split |= bool(inner.any())
        keeps[a] = separated(keep, lines[a], closed[a])
    if not split:  # no span can be split: their curves' every point back
        for a in wanted:
            keeps[a][:] = True
    return True


def _nearest_edge(ring: Array, q: Array) -> int:
    """The edge of a closed kept polyline nearest the point ``q``."""
    nxt = np.roll(ring, -1, axis=0)
    d = segment_distances(ring, nxt, np.broadcast_to(q, ring.shape))
    return int(np.argmin(d))
