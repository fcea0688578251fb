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
   without them (:func:`.prune.pruned`), and a last round measures every point;
   the deviations reported are then each point's distance to the whole curve
   as :func:`spline.nearest.distances` finds it (never less than the true one;
   more where a long loopy segment has its nearest point away from the
   samples), over the segments whose control boxes come within its span's
   distance: a scribble passes its points on other segments too.

The steps live in :mod:`.start` (1), :mod:`.refine` (2, 3) and :mod:`.prune` (4).

A curve follows a smooth path with fewer points than a polyline, so the
starts tried are the end points alone (``c`` infinite) and ``c = 8, 1``;
the one that ends with the fewest points is pruned.  Points at the kept
positions have deviation 0; the first and last points of an open curve are
always kept, and a closed curve keeps its first.  With ``keep_simple`` a kept
polygon that crosses itself gets points back in the crossing spans first.
"""

from __future__ import annotations

import sys
import types
from collections.abc import Callable
from dataclasses import dataclass, replace
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..builder.curve import Curve, build
from ..errors import SplineError
from ..points import (
    Array,
    Index,
    Prepared,
    per_point,
    per_point_vectors,
    positive,
    prepare_points,
)
from .prune import pruned
from .refine import refined
from .start import polyline_start

STARTS = (np.inf, 8.0, 1.0)  # the ends alone, and Douglas-Peucker within 8 TOL and TOL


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
    per = per_point_kwargs(prep, kwargs)
    relax_of: Callable[..., Any] | None = None
    simple_input = True
    if keep_simple:
        from ..analysis.crossings import polygon_simple
        from ..relax import keep_simple as relax_of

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
        keep = polyline_start(p, closed, c * tol)
        found = refined(keep, p, closed, tol, curve_of)
        if best is None or found[0].sum() < best[0].sum():
            best = found
        if best[0].sum() <= (3 if closed else 2):
            break
    assert best is not None
    keep = pruned(best[0], p, closed, tol, curve_of)
    keep, curve, relaxed, dev = refined(keep, p, closed, tol, curve_of)  # measures it all
    return result(points, prep, closed, keep, curve, relaxed, dev, tol, keep_simple)


def per_point_kwargs(prep: Prepared, build_kwargs: dict[str, Any]) -> dict[str, Array]:
    """The per-point values among ``build_kwargs`` (given per input point), per distinct point."""
    per: dict[str, Array] = {}
    for key in ("tension", "bias_value"):
        value = build_kwargs.get(key)
        if value is not None and np.ndim(value) > 0:
            per[key] = per_point(value, key, prep)
    if build_kwargs.get("given_tangents") is not None:
        per["given_tangents"] = per_point_vectors(build_kwargs["given_tangents"], "given_tangents",
                                                  prep)  # fmt: skip
    return per


def result(
    points: ArrayLike, prep: Prepared, closed: bool, keep: NDArray[np.bool_], curve: Curve,
    relaxed: Any, dev: Array, tol: float, keep_simple: bool,
) -> Simplified:  # fmt: skip
    """The :class:`Simplified` of the distinct points ``keep`` kept, the ``curve`` through
    them (``relaxed``: what keep_simple did on them) and the points' deviations ``dev``:
    indices made input indices."""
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
        copies = tail[(raw[tail] == prep.p[0]).all(axis=1)]
    dev = _to_the_curve(curve.segments, prep.p, dev, np.cumsum(keep) - 1)
    deviation = _per_input(dev, prep.index, prep.n_input, copies)
    if relaxed is not None:
        relaxed = _relaxed_per_input(relaxed, kept, prep.n_input)
    elif keep_simple:  # the input polygon is not simple: nothing relaxed
        from ..relax import Relaxed

        as_built = Relaxed(
            curve, curve.tension, curve.tension, np.zeros(0, np.intp), 0, False, False
        )
        relaxed = _relaxed_per_input(as_built, kept, prep.n_input)
    return Simplified(curve, kept, deviation, float(dev.max(initial=0.0)), tol, relaxed)


def _to_the_curve(segments: Array, p: Array, dev: Array, span: Index) -> Array:
    """Each point's distance to the whole curve: its deviation (measured on its span's
    segments, at most the tolerance) or nearer, where another part of the curve passes
    closer (a scribble that comes back by it).  Only segments whose control box lies
    within the point's deviation are measured, but its span's own (``span``), which the
    deviation measured."""
    from ..analysis.crossings.near import near
    from ..nearest import distances

    out = dev.copy()
    if not len(segments):
        return out
    for lo in range(0, len(p), _POINTS):  # a block of points at a time: bounded memory
        q, reach = p[lo : lo + _POINTS], dev[lo : lo + _POINTS]
        point, segment = near(segments, q, reach)
        other = segment != span[lo + point]
        point, segment = point[other], segment[other]
        d, _ = distances(segments[segment], q[point])
        np.minimum.at(out, lo + point, d)
    return out


_POINTS = 1 << 14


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


class _CallableModule(types.ModuleType):
    """This package, callable: ``spline.simplify(points, tolerance, ...)`` is
    :func:`simplify` (the call the library's users are given), and the package
    keeps its members (``spline.simplify.simplify``, ``spline.simplify.Simplified``, its
    modules)."""

    def __call__(self, points: ArrayLike, tolerance: float, **kwargs: Any) -> Simplified:
        return simplify(points, tolerance, **kwargs)


sys.modules[__name__].__class__ = _CallableModule
