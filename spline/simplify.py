"""``simplify``: a subset of the points whose curve passes within a tolerance of them all.

Notation: ``p`` the distinct points ``(n, 2)``, ``TOL`` the tolerance, a
*span* the input points from one kept point to the next (the points the
curve's segment between those two kept points stands for), ``D`` a point's
deviation: its distance to the curve.

Method:

1. a start: Douglas-Peucker on the polyline, within ``c TOL`` (vectorised,
   level by level: every span farther than that from its chord is split,
   all spans of a level at once, at the middle of its points beyond the
   limit rather than at the farthest: on noisy data the farthest point is
   the worst outlier);
2. the curve is built through the kept points, with the requested tangents,
   bias, bound and tension (and ``keep_simple`` when asked), and every point
   is measured against the segment of its span and the two next to it, on
   the Bezier segments themselves (:func:`spline.nearest.distances`: the
   distance to a point of the curve, so never less than the true one);
3. every span with a point farther than ``TOL`` gets the middle one of its
   straying points back, all such spans of a round at once, and 2 repeats;
   it ends, at the latest when every point is kept (the curve then passes
   through every point).

4. kept points are taken out again where the curve stays within ``TOL``
   without them (:func:`_pruned`), and a last round measures every point.

A curve follows a smooth path with fewer points than a polyline, so the
starts tried are the end points alone (``c`` infinite) and ``c = 8, 1``;
the one that ends with the fewest points is pruned.  Points at the kept
positions have deviation 0; the first and last points of an open curve are
always kept, and a closed curve keeps its first.  With ``keep_simple`` a kept
polygon that crosses itself gets points back in the crossing spans first.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, replace
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .builder.curve import Curve, build
from .errors import SplineError
from .nearest import distances
from .points import Array, Index, per_point, per_point_vectors, positive, prepare_points

STARTS = (np.inf, 8.0, 1.0)  # the ends alone, and Douglas-Peucker within 8 TOL and TOL
CYCLES = 3


@dataclass(frozen=True, eq=False)
class Simplified:
    """The result of :func:`simplify`.

    Attributes
    ----------
    curve : Curve
        The curve through the kept points (its ``index`` holds their input
        indices, its ``dropped`` the input's repeated points).
    kept : (r,) int array
        Input indices of the kept points, ascending.
    deviation : (n_input,) array
        Per input point, its distance to ``curve`` (an upper bound of it, see
        :mod:`spline.nearest`; a repeated point has its kept copy's).
    max_deviation : float
        The largest of ``deviation``: at most the tolerance.
    tolerance : float
    relaxed : Relaxed or None
        ``keep_simple``'s result on the kept points (None without it).
    """

    curve: Curve
    kept: Index
    deviation: Array
    max_deviation: float
    tolerance: float
    relaxed: Any = None


def _segment_distances(a: Array, b: Array, q: Array) -> Array:
    """Distance from each ``q`` to the segment from ``a`` to ``b`` (rows ``(m, 2)``)."""
    d = b - a
    w = q - a
    dd = (d * d).sum(axis=1)
    with np.errstate(invalid="ignore", divide="ignore"):
        u = np.clip(np.where(dd > 0, (w * d).sum(axis=1) / dd, 0.0), 0.0, 1.0)
    r = w - u[:, None] * d
    out: Array = np.hypot(r[:, 0], r[:, 1])
    return out


def _spans(keep: NDArray[np.bool_]) -> tuple[Index, Index]:
    """The kept indices, and the span of every point (the kept point it follows)."""
    idx = np.flatnonzero(keep)
    span = np.cumsum(keep) - 1
    return idx, span


def _splits(dev: Array, span: Index, limit: float) -> Index:
    """Per span with points farther than ``limit``, the middle one of those points.

    The middle, not the farthest: on noisy data the farthest point is the
    worst outlier, and a curve through outliers strays again beside them.
    """
    where = np.flatnonzero(dev > limit)
    if not len(where):
        return where
    s = span[where]
    starts = np.flatnonzero(np.concatenate([[True], s[1:] != s[:-1]]))
    ends = np.append(starts[1:], len(s))
    out: Index = where[(starts + ends - 1) // 2]
    return out


def _touching(keep: NDArray[np.bool_], p: Array, closed: bool) -> bool:
    """Whether two neighbouring kept points are equal."""
    idx = np.flatnonzero(keep)
    nxt = np.roll(idx, -1) if closed else idx[1:]
    return bool((p[idx[: len(nxt)]] == p[nxt]).all(axis=1).any())


def _separated(keep: NDArray[np.bool_], p: Array, closed: bool) -> NDArray[np.bool_]:
    """``keep`` with no two consecutive kept points equal (a path back to where it was).

    The point after the first of two equal kept points differs from it (the
    points are distinct from their neighbours): it is kept too.
    """
    while True:
        idx = np.flatnonzero(keep)
        nxt = np.roll(idx, -1) if closed else idx[1:]
        same = (p[idx[: len(nxt)]] == p[nxt]).all(axis=1)
        if not same.any():
            return keep
        keep[(idx[: len(nxt)][same] + 1) % len(p)] = True


def _polyline_start(p: Array, closed: bool, limit: float) -> NDArray[np.bool_]:
    """Douglas-Peucker's split of the polyline within ``limit``, level by level.

    Every span farther than ``limit`` from its chord is split, all spans of a
    level at once, at the middle of its points beyond the limit
    (:func:`_splits`) rather than at the farthest.
    """
    n = len(p)
    ext = np.concatenate([p, p[:1]]) if closed else p
    keep = np.zeros(len(ext), dtype=bool)
    keep[0] = keep[-1] = True
    if closed:  # a triangle starts the ring: the first point, the farthest, the farthest off
        far = max(int(np.argmax(np.hypot(*(p - p[0]).T))), 1)
        keep[far] = True
        off = _segment_distances(
            np.broadcast_to(p[0], p.shape), np.broadcast_to(p[far], p.shape), p
        )
        off[[0, far]] = -1.0
        keep[int(np.argmax(off))] = True
    while True:
        idx, span = _spans(keep)
        span = np.minimum(span, len(idx) - 2)
        dev = _segment_distances(ext[idx[span]], ext[idx[span + 1]], ext)
        dev[idx] = 0.0
        add = _splits(dev, span, limit)
        if not len(add):
            return _separated(keep[:n], p, closed)
        keep[add] = True


def simplify(
    points: ArrayLike,
    tolerance: float,
    *,
    closed: bool = False,
    keep_simple: bool = False,
    **build_kwargs: Any,
) -> Simplified:
    """The curve through a subset of ``points`` that passes within ``tolerance`` of them all.

    Parameters
    ----------
    points : (n, 2) array_like
    tolerance : float > 0
        Every input point lies within it of the returned curve, measured on
        the Bezier segments (module notes).
    closed : bool
    keep_simple : bool
        Build each candidate with :func:`spline.relax.keep_simple` (a simple
        polygon's curve stays simple), and measure that curve.
    **build_kwargs
        :func:`spline.build`'s keywords (``tangents``, ``bias``, ``tension``,
        ``bias_value``, ``bound``, ``given_tangents``); per-point values are
        given per input point.  ``ends='paper'`` is refused: its curve does
        not reach the first and last points.

    Examples
    --------
    >>> a = np.linspace(0, np.pi, 200)
    >>> r = simplify(np.c_[np.cos(a), np.sin(a)], 1e-3)
    >>> len(r.kept) < 20, r.max_deviation <= 1e-3, r.kept[[0, -1]].tolist()
    (True, True, [0, 199])
    """
    tol = positive(tolerance, "tolerance")
    if not isinstance(closed, bool | np.bool_):
        raise SplineError(f"`closed` must be a bool, got {closed!r}")
    closed = bool(closed)
    if build_kwargs.get("ends", "parabola") == "paper":
        raise SplineError("`ends='paper'` does not reach the end points; simplify needs 'parabola'")
    prep = prepare_points(points, closed)
    p = prep.p
    kwargs = dict(build_kwargs)
    per: dict[str, Array] = {}
    for key in ("tension", "bias_value"):
        value = kwargs.get(key)
        if value is not None and np.ndim(value) > 0:
            per[key] = per_point(value, key, prep)
    if kwargs.get("given_tangents") is not None:
        per["given_tangents"] = per_point_vectors(kwargs["given_tangents"], "given_tangents", prep)
    relax_of: Callable[..., Any] | None = None
    simple_input = True
    if keep_simple:
        from .analysis.crossings import polygon_simple
        from .relax import keep_simple as relax_of

        simple_input = polygon_simple(p, closed)
        if not simple_input:  # keep_simple does nothing (and says so): build plainly
            relax_of = None

    def curve_of(idx: Index) -> tuple[Curve, Any]:
        kw = {**kwargs, **{key: value[idx] for key, value in per.items()}}
        if relax_of is None:
            return build(p[idx], closed=closed, **kw), None
        relaxed = relax_of(p[idx], closed=closed, **kw)
        return relaxed.curve, relaxed

    best: tuple[NDArray[np.bool_], Curve, Any, Array] | None = None
    for c in STARTS:
        keep = _polyline_start(p, closed, c * tol)
        found = _refined(keep, p, closed, tol, curve_of)
        if best is None or found[0].sum() < best[0].sum():
            best = found
        if best[0].sum() <= (3 if closed else 2):
            break
    assert best is not None
    keep = _pruned(best[0], p, closed, tol, curve_of)
    keep, curve, relaxed, dev = _refined(keep, p, closed, tol, curve_of)  # measures it all
    idx = np.flatnonzero(keep)
    kept = prep.index[idx]
    if not closed:  # an open curve ends at its last input row, even a repeat
        kept[-1] = prep.n_input - 1
    dropped = _dropped(prep.index, prep.n_input, closed)
    curve = replace(curve, index=kept[curve.index], dropped=dropped)
    copies = None
    if closed:  # the trailing input rows equal to the first point close the ring
        tail = np.arange(prep.index[-1] + 1, prep.n_input)
        raw = np.asarray(points, dtype=np.float64)
        copies = tail[(raw[tail] == p[0]).all(axis=1)]
    deviation = _per_input(dev, prep.index, prep.n_input, copies)
    if relaxed is not None:
        relaxed = _relaxed_per_input(relaxed, kept, prep.n_input)
    elif keep_simple:  # the input polygon is not simple: nothing relaxed
        from .relax import Relaxed

        as_built = Relaxed(
            curve, curve.tension, curve.tension, np.zeros(0, np.intp), 0, False, False
        )
        relaxed = _relaxed_per_input(as_built, kept, prep.n_input)
    return Simplified(curve, kept, deviation, float(dev.max(initial=0.0)), tol, relaxed)


def _refined(
    keep: NDArray[np.bool_],
    p: Array,
    closed: bool,
    tol: float,
    curve_of: Callable[[Index], tuple[Curve, Any]],
) -> tuple[NDArray[np.bool_], Curve, Any, Array]:
    """Points added back, the middle of every straying span's strays per round, until none strays.

    A round measures again only the points whose segment, or a segment beside
    it, changed (an added point moves its neighbours' tangents, nothing else).
    """
    keep = keep.copy()
    dev = np.full(len(p), np.inf)
    before: tuple[Index, Array] | None = None
    while True:
        idx, span = _spans(keep)
        curve, relaxed = curve_of(idx)
        if relaxed is not None and not relaxed.polygon_simple:
            # the kept polygon crosses itself (the input's does not): points back there
            keep = _uncrossed(keep, p, closed)
            continue
        seg = curve.segments
        fresh = _changed(before, idx, seg, closed)
        k = len(seg)
        stale = fresh[np.minimum(span, k - 1)]
        for step in (-1, 1):
            other = span + step
            other = other % k if closed else np.clip(other, 0, k - 1)
            stale |= fresh[other]
        where = np.flatnonzero(stale)
        dev[where] = deviations(seg, closed, p[where], span[where], tol)
        dev[idx] = 0.0
        add = _splits(dev, span, tol)
        if not len(add):
            return keep, curve, relaxed, dev
        before = idx, seg
        keep[add] = True
        keep = _separated(keep, p, closed)


def _pruned(
    keep: NDArray[np.bool_],
    p: Array,
    closed: bool,
    tol: float,
    curve_of: Callable[[Index], tuple[Curve, Any]],
) -> NDArray[np.bool_]:
    """Kept points taken out again where the curve stays within ``tol`` without them.

    Taking out kept point ``j`` changes the tangents at ``j - 1`` and ``j +
    1``, so segments ``j - 2`` to ``j + 1`` only: every fourth kept point is
    tried at once (their reaches do not overlap), and each one whose reach
    then strays is put back.  Four passes make a cycle; cycles repeat while
    they take points out, at most ``CYCLES``.  A stray outside every reach
    (``keep_simple`` relaxes the whole curve) puts the whole pass back.
    """
    keep = keep.copy()
    need = 3 if closed else 2
    for _ in range(CYCLES):
        taken = 0
        for r in range(4):
            idx = np.flatnonzero(keep)
            pos = np.arange(len(idx))
            lo, hi = (2, len(idx) - 3) if closed else (1, len(idx) - 2)
            tried = pos[(pos >= lo) & (pos <= hi) & (pos % 4 == r)]
            if not len(tried) or len(idx) - len(tried) < need:
                continue
            trial = keep.copy()
            trial[idx[tried]] = False
            if _touching(trial, p, closed):
                continue  # two kept copies of one place would be neighbours (a loop)
            t_idx, span = _spans(trial)
            curve, relaxed = curve_of(t_idx)
            if relaxed is not None and not relaxed.polygon_simple:
                continue  # the kept polygon would cross itself
            dev = deviations(curve.segments, closed, p, span, tol)
            dev[t_idx] = 0.0
            stray = np.flatnonzero(dev > tol)
            first = idx[np.maximum(tried - 2, 0)]  # the reach of each tried point
            last = idx[np.minimum(tried + 2, len(idx) - 1)]
            owner = np.searchsorted(first, stray, side="right") - 1
            inside = (owner >= 0) & (stray <= last[np.maximum(owner, 0)])
            if not inside.all():
                continue  # a change beyond the reaches: keep this pass's points
            trial[idx[tried[np.unique(owner)]]] = True
            taken += int(np.count_nonzero(~trial[idx[tried]]))
            keep = trial
        if not taken:
            break
    return keep


def _uncrossed(keep: NDArray[np.bool_], p: Array, closed: bool) -> NDArray[np.bool_]:
    """``keep`` with the middle point of every span whose edge of the kept polygon crosses another.

    Spans without a point inside them cannot be split; the others get theirs,
    so that at the latest every point is kept (the input polygon is simple).
    """
    from .analysis.crossings import crossing_edges

    idx = np.flatnonzero(keep)
    spans = crossing_edges(p[idx], closed)
    ends = np.append(idx[1:], len(p)) if closed else np.append(idx[1:], idx[-1])
    middle = (idx[spans] + ends[spans]) // 2
    inside = middle > idx[spans]
    keep = keep.copy()
    keep[middle[inside] % len(p)] = True
    if not inside.any():  # no span to split: every point of those spans is kept already
        keep[:] = True
    return _separated(keep, p, closed)


def _changed(
    before: tuple[Index, Array] | None, idx: Index, seg: Array, closed: bool
) -> NDArray[np.bool_]:
    """Per segment: not the same segment, between the same points, as the round before."""
    if before is None:
        return np.ones(len(seg), dtype=bool)
    old_idx, old_seg = before
    ends = np.roll(idx, -1) if closed else idx[1:]
    old_ends = np.roll(old_idx, -1) if closed else old_idx[1:]
    starts = idx[: len(seg)]
    pos = np.minimum(np.searchsorted(old_idx[: len(old_seg)], starts), len(old_seg) - 1)
    same = (old_idx[pos] == starts) & (old_ends[pos] == ends[: len(seg)])
    same &= (old_seg[pos] == seg).all(axis=(1, 2))
    out: NDArray[np.bool_] = ~same
    return out


def deviations(segments: Array, closed: bool, q: Array, span: Index, tol: float = 0.0) -> Array:
    """Each point's distance to the curve: its span's segment, else the nearer of the two beside.

    ``span[i]`` is the segment of point ``q[i]`` (``segments`` ``(k, 4, 2)``).
    The segments beside are measured only for points farther than ``tol``
    from their own (an upper bound within ``tol`` is all that is needed).
    """
    k = len(segments)
    span = np.minimum(span, k - 1)  # an open curve's last point ends the last segment
    best, _ = distances(segments[span], q)
    far = np.flatnonzero(best > tol)
    if not len(far):
        return best
    for step in (-1, 1):
        other = span[far] + step
        other = other % k if closed else np.clip(other, 0, k - 1)
        d, _ = distances(segments[other], q[far])
        best[far] = np.minimum(best[far], d)
    return best


def _dropped(index: Index, n_input: int, closed: bool) -> tuple[int, ...]:
    """The input's repeated points; an open curve's last run is stood for by its last copy."""
    used = np.zeros(n_input, dtype=bool)
    used[index] = True
    if not closed:
        used[index[-1]] = False
        used[n_input - 1] = True
    return tuple(int(i) for i in np.flatnonzero(~used))


def _per_input(
    values: Array, index: Index, n_input: int, closed_copies: Index | None = None
) -> Array:
    """Values of the distinct points spread to every input point (a repeat takes its copy's)."""
    if len(index) == n_input:
        return values
    owner = np.maximum(np.searchsorted(index, np.arange(n_input), side="right") - 1, 0)
    if closed_copies is not None and len(closed_copies):
        owner[closed_copies] = 0  # a closed ring's closing copies are its first point
    out: Array = values[owner]
    return out


def _relaxed_per_input(relaxed: Any, kept: Index, n_input: int) -> Any:
    """``keep_simple``'s result on the kept points, its point indices made input indices."""
    tension = np.full(n_input, np.nan)
    requested = np.full(n_input, np.nan)
    tension[kept] = relaxed.tension
    requested[kept] = relaxed.requested
    return replace(
        relaxed,
        tension=tension,
        requested=requested,
        relaxed=kept[relaxed.relaxed],
    )
