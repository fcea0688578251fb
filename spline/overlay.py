"""The geometry of the drawing overlays: what to draw over a curve, in its own coordinates.

Notation: ``p`` points ``(n, 2)``, ``m`` tangents (here unit directions
``T0``, ``T1`` per segment, from :attr:`Curve.directions`), ``d`` chord
vectors ``p1 - p0``, ``h`` chord lengths, ``s`` segment parameter, ``t``
tension, ``S`` the drawing's size (the larger side of its bounding box),
``k`` curvature.

Every function returns plain primitives (points, line ends, polylines) in the
curve's coordinates (y up); a drawing program only formats them.  Sizes are
fractions of ``S`` (:data:`SIZES`), so markers keep their look at any scale:
a point's circle has radius ``E / 200``, a control point's square half side
``E / 250``, a tangent line is ``E / 12.5`` long (centred on its point), the
inflection and crossing markers have radius ``E / 120``.

The curvature comb samples each segment at ``COMB_SAMPLES`` evenly spaced
``s`` (both ends included) and draws the tooth ``-k N`` from each sample,
``N`` the unit left normal (positive ``k`` turns left), so teeth point away
from the centre of curvature; the scale makes the longest finite tooth
``E / 10``.  Samples at a cusp (infinite ``k``) and on straight segments
(:func:`spline.analysis.inflection.straight`) get no tooth.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .analysis.inflection import straight
from .bezier import cross, curvature, derivative, point
from .builder.curve import Curve
from .builder.natural import natural_records
from .errors import SplineError
from .points import Array

COMB_SAMPLES = 17
SIZES = {
    "point": 1 / 200,  # circle radius of an input point
    "handle": 1 / 250,  # half side of a control point's square
    "tangent": 1 / 25,  # half length of a tangent line
    "marker": 1 / 120,  # circle radius of an inflection or a crossing
    "comb": 1 / 10,  # the longest comb tooth
    "line": 1 / 1000,  # stroke width of overlay lines
    "compare": 1 / 500,  # stroke width of the comparisons (the curves' default)
    "dash": 1 / 200,  # the unit of comparison dash patterns: the longest period is E/14
    "text": 1 / 30,  # legend font size
}


class Comb(NamedTuple):
    """Curvature comb: teeth ``base`` to ``tip`` ``(k, m, 2)``; ``tip = base - scale k N``."""

    base: Array
    tip: Array
    scale: float


class Reflection(NamedTuple):
    """Case ii/iii segments ``(q,)``: the mirrored ``T0`` line ``(q, 2, 2)`` and crossings."""

    segment: NDArray[np.intp]
    line: Array
    crossing: Array


def sizes(size: float) -> dict[str, float]:
    """Marker sizes and widths for a drawing of size ``S``: :data:`SIZES` times ``S``.

    >>> sizes(200.0)["point"], sizes(200.0)["comb"]
    (1.0, 20.0)
    """
    e = float(size)
    if not np.isfinite(e) or e <= 0:
        raise SplineError(f"`size` must be a finite number > 0, got {size!r}")
    return {name: fraction * e for name, fraction in SIZES.items()}


def _curve(curve: object) -> Curve:
    if not isinstance(curve, Curve):
        raise SplineError(f"`curve` must be a spline.Curve, got {type(curve).__name__}")
    return curve


def polygon(curve: Curve) -> Array:
    """The control polygon ``(n, 2)`` or ``(n + 1, 2)``: the points, a closed one back to the first.

    >>> from spline import build
    >>> polygon(build([[0, 0], [1, 1], [2, 0]], closed=True)).tolist()
    [[0.0, 0.0], [1.0, 1.0], [2.0, 0.0], [0.0, 0.0]]
    """
    p = _curve(curve).points
    out: Array = np.concatenate([p, p[:1]]) if curve.closed else p.copy()
    return out


def tangent_lines(curve: Curve, size: float) -> Array:
    """Lines ``(q, 2, 2)`` along the tangent direction at every point a segment touches.

    Each is ``p -/+ L T`` with ``L = E / 25``; the direction at a point is the
    one of the segment leaving it, else of the segment arriving.

    >>> from spline import build
    >>> tangent_lines(build([[0, 0], [1, 1], [2, 0]]), 25.0)[1].tolist()
    [[0.0, 1.0], [2.0, 1.0]]
    """
    c = _curve(curve)
    half = sizes(size)["tangent"]
    index = np.concatenate([c.start, c.end])
    e = natural_records(c).directions
    direction = np.concatenate([e[:, 0], e[:, 1]])
    used, first = np.unique(index, return_index=True)
    p, e = c.points[used], direction[first]
    return np.stack([p - half * e, p + half * e], axis=1)


def handles(curve: Curve) -> tuple[Array, Array]:
    """Handle lines ``(2k, 2, 2)`` (``p0-c1`` then ``c2-p1`` per segment) and control points.

    The control points ``(2k, 2)`` are ``c1, c2`` per segment, in order.

    >>> from spline import build
    >>> lines, controls = handles(build([[0, 0], [3, 0]]))
    >>> lines.tolist(), controls.tolist()
    ([[[0.0, 0.0], [1.0, 0.0]], [[2.0, 0.0], [3.0, 0.0]]], [[1.0, 0.0], [2.0, 0.0]])
    """
    seg = _curve(curve).segments
    lines = np.stack([seg[:, :2], seg[:, 2:]], axis=1).reshape(-1, 2, 2)
    return lines, seg[:, 1:3].reshape(-1, 2)


def apex_triangles(curve: Curve) -> Array:
    """Triangles ``(q, 3, 2)`` ``[p0, apex, p1]`` of the case i segments, in segment order.

    The apex is ``p0 + x T0 = p1 - y T1`` where ``x T0 + y T1 = d`` (:attr:`Curve.apex`).

    >>> from spline import build
    >>> apex_triangles(build([[0, 0], [1, 1], [2, 0]]))[0].tolist()
    [[0.0, 0.0], [0.5, 1.0], [1.0, 1.0]]
    """
    c = _curve(curve)
    keep = c.case == 1
    return np.stack([c.points[c.start[keep]], c.apex[keep], c.points[c.end[keep]]], axis=1)


def reflections(curve: Curve) -> Reflection:
    """The mirrored tangent and the chord crossing of each case ii or iii segment.

    The line runs from ``p0`` to ``p0 + a0 T0'``, ``T0'`` the mirror of ``T0``
    in the chord and ``a0`` the natural magnitude: the apex of the triangle
    the reflected solve uses.  With ``f_j = cross(u, c_j - p0)`` the control
    points' offsets from the chord (``u = d / h``), the segment's offset is
    ``3 s (1 - s) ((1 - s) f1 + s f2)``: it crosses the chord at
    ``s = f1 / (f1 - f2)``; NaN rows where ``f1, f2`` do not change sign.

    >>> from spline import build
    >>> r = reflections(build([[0, 0], [1, 0], [2, 1], [3, 1]]))
    >>> r.segment.tolist(), r.crossing.round(12).tolist()
    ([1], [[1.5, 0.5]])
    """
    c = _curve(curve)
    idx = np.flatnonzero((c.case == 2) | (c.case == 3))
    seg = c.segments[idx]
    p0, d = seg[:, 0], seg[:, 3] - seg[:, 0]
    u = d / np.hypot(d[:, 0], d[:, 1])[:, None]
    nat = natural_records(c)
    e0 = nat.directions[idx, 0]
    mirrored = 2.0 * np.einsum("ij,ij->i", e0, u)[:, None] * u - e0
    line = np.stack([p0, p0 + nat.natural[idx, :1] * mirrored], axis=1)
    f1, f2 = (cross(u, seg[:, j] - p0) for j in (1, 2))
    with np.errstate(invalid="ignore", divide="ignore"):
        s = np.where(f1 * f2 < 0, f1 / (f1 - f2), np.nan)
    crossing = point(seg, s, np.arange(len(idx))) if len(idx) else np.zeros((0, 2))
    return Reflection(idx, line, crossing)


def marked_points(curve: Curve) -> tuple[Array, Array]:
    """Inflections ``(m, 2)`` and self-intersections ``(q, 2)``, as :func:`spline.report.report`.

    >>> from spline import build
    >>> bends, crossings = marked_points(build([[0, 0], [1, 0], [2, 1], [3, 1]]))
    >>> bends.round(12).tolist(), crossings.shape
    ([[1.5, 0.5]], (0, 2))
    """
    return marked_points_each([_curve(curve)])[0]


def marked_points_each(curves: Sequence[Curve]) -> list[tuple[Array, Array]]:
    """:func:`marked_points` of each curve, from one report of the set
    (:func:`spline.report.reports`).

    >>> from spline import build
    >>> two = [build([[0, 0], [1, 0], [2, 1], [3, 1]]), build([[0, 0], [1, 1]])]
    >>> found = marked_points_each(two)
    >>> [(len(b), len(x)) for b, x in found]
    [(1, 0), (0, 0)]
    """
    from .report import reports

    out = []
    for r in reports([_curve(c) for c in curves]):
        bends = r.located[0].point.reshape(-1, 2).astype(np.float64)
        out.append((bends, np.array(r.self_intersections, dtype=np.float64).reshape(-1, 2)))
    return out


def bounds(points: ArrayLike) -> tuple[float, float, float, float]:
    """``(xmin, ymin, xmax, ymax)`` of points ``(..., 2)``, NaN rows ignored (zeros if none).

    >>> bounds([[[0, 1], [2, -1]], [[np.nan, np.nan], [1, 3]]])
    (0.0, -1.0, 2.0, 3.0)
    """
    p = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    p = p[np.isfinite(p).all(axis=1)]
    if len(p) == 0:
        return (0.0, 0.0, 0.0, 0.0)
    lo, hi = p.min(axis=0), p.max(axis=0)
    return (float(lo[0]), float(lo[1]), float(hi[0]), float(hi[1]))


class Legend(NamedTuple):
    """Legend rows in drawn coordinates (y down): ``keys`` ``(r, 2, 2)``, ``anchors`` ``(r, 2)``."""

    keys: Array
    anchors: Array
    bbox: tuple[float, float, float, float]
    size: float


def legend_rows(box: ArrayLike, rows: int, longest: int, size: float) -> Legend:
    """Where legend rows go: under ``box`` (drawn coordinates, y down), left aligned.

    With text size ``f = E / 30`` row ``j`` has its baseline at
    ``ymax + 1.5 f (j + 1)``, a key line ``3 f`` long at ``0.35 f`` above it, and
    its text from ``x = xmin + 3.5 f``; ``bbox`` assumes ``0.6 f`` per character.

    >>> g = legend_rows([0, 0, 30, 30], 2, 4, 30.0)
    >>> g.keys[1].tolist(), g.anchors[1].tolist(), g.bbox
    ([[0.0, 32.65], [3.0, 32.65]], [3.5, 33.0], (0.0, 30.0, 5.9, 33.5))
    """
    x0, _, _, y1 = (float(v) for v in np.asarray(box, dtype=np.float64))
    f = sizes(size)["text"]
    base = y1 + 1.5 * f * (np.arange(rows) + 1.0)
    key_y = base - 0.35 * f
    keys = np.stack(
        [np.stack([np.full(rows, x0), key_y], 1), np.stack([np.full(rows, x0 + 3 * f), key_y], 1)],
        axis=1,
    )
    anchors = np.stack([np.full(rows, x0 + 3.5 * f), base], 1)
    right = x0 + 3.5 * f + 0.6 * f * longest
    return Legend(keys, anchors, (x0, y1, right, float(base[-1]) + 0.5 * f), f)


def comb(curve: Curve, size: float, samples: int = COMB_SAMPLES) -> Comb:
    """The curvature comb: teeth ``base -> base - scale k N`` at ``samples`` ``s`` per segment.

    ``scale = (E / 10) / max |k|`` over the finite samples (0 on a straight
    curve); ``N`` is the unit left normal, so a tooth points away from the
    centre of curvature.

    >>> from spline import build
    >>> c = comb(build([[1, 0], [0, 1], [-1, 0], [0, -1]], closed=True), 10.0, samples=3)
    >>> tooth = c.tip - c.base
    >>> c.base.shape, round(float(np.hypot(tooth[..., 0], tooth[..., 1]).max()), 12)
    ((4, 3, 2), 1.0)
    """
    c = _curve(curve)
    if isinstance(samples, bool) or not isinstance(samples, int) or samples < 2:
        raise SplineError(f"`samples` must be an int >= 2, got {samples!r}")
    longest = sizes(size)["comb"]
    s = np.linspace(0.0, 1.0, samples)
    base = point(c.segments, s)
    tangent = derivative(c.segments, s)
    k = curvature(c.segments, s)
    speed = np.hypot(tangent[..., 0], tangent[..., 1])
    # collinear control points: rounding noise in k would be scaled up to full teeth
    ok = np.isfinite(k) & (speed > 0) & ~straight(c.segments)[:, None]
    k = np.where(ok, k, 0.0)
    top = float(np.abs(k).max())
    scale = longest / top if top > 0 else 0.0
    with np.errstate(invalid="ignore", divide="ignore"):
        normal = np.stack([-tangent[..., 1], tangent[..., 0]], axis=-1) / speed[..., None]
    tooth = np.where(ok[..., None], -scale * k[..., None] * normal, 0.0)
    return Comb(base, base + tooth, scale)


def relaxed_points(curve: Curve, relaxed: Sequence[int] | ArrayLike) -> Array:
    """Positions ``(q, 2)`` of the points that ``--keep-simple`` relaxed (input indices).

    >>> from spline import build
    >>> relaxed_points(build([[0, 0], [1, 1], [2, 0]]), [1]).tolist()
    [[1.0, 1.0]]
    """
    out: Array = curve.points[np.isin(curve.index, np.asarray(relaxed, dtype=np.intp))]
    return out
