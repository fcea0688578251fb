"""The geometry report of a curve: plain data, ready to print or dump as JSON.

Notation: ``p`` points, ``s`` segment parameter, ``t`` tension, ``a0, a1`` the
natural magnitudes (before tension) of a segment, ``C`` its chord, ``E`` the
curve's extent (bounding box diagonal).

Everything is computed on the exact Bezier segments; only the search for
self-intersections flattens the curve, by default within ``1e-6 E``
(``DEFAULT_TOLERANCE``), before refining them on the segments.  The area is
the absolute value of the signed area (for a self-crossing curve the integral
of the winding number: a figure eight's two lobes cancel); ``orientation``
gives its sign.  The report's values (:meth:`Report.as_dict`) are Python
floats, ints, bools, strings, tuples, lists, dicts and None only.

Decision: the per-point and per-segment records (``inflections``, ``cusps``,
``segment_info``) are built from arrays on first use, not by :func:`report`:
on a million segments the records cost more than the geometry, and a caller
that only counts them (``check``'s text) never needs them.  The arrays stay
available as ``Report.located`` and ``Report.table`` (:mod:`spline.analysis.records`,
itself built on first use from ``Report.curve``).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from functools import cached_property
from typing import Any, NamedTuple, TypedDict

import numpy as np
from numpy.typing import NDArray

from .analysis.convexity import convex, convex_each
from .analysis.crossings import Crossings, self_intersections
from .analysis.crossings.between import Between
from .analysis.inflection import Located, special_points
from .analysis.records import (
    SegmentInfo,
    SegmentTable,
    case_counts,
    records,
    segment_info,
    segment_table,
)
from .analysis.shape import Shape, shape_of
from .builder.curve import Curve
from .errors import SplineError
from .length import shape_length
from .parallel import concurrently
from .points import Array, Index, offsets_of, positive
from .region import bbox, contains_each, contains_polygon, signed_area, signed_areas

__all__ = [
    "DEFAULT_TOLERANCE", "KEYS", "Between", "PointInfo", "Report", "SegmentInfo", "SegmentTable",
    "between", "case_counts", "polygon_problem", "records", "report", "reports", "segment_info",
    "segment_table", "set_tolerance",
]  # fmt: skip

DEFAULT_TOLERANCE = 1e-6
KEYS = (
    "closed", "points", "segments", "dropped", "convex", "simple", "self_intersections",
    "overlap", "inflections", "cusps", "contains_polygon", "length", "area", "orientation", "bbox",
    "tolerance", "segment_info",
)  # fmt: skip


class PointInfo(TypedDict):
    """A located point: its segment, parameter and position."""

    segment: int
    s: float
    point: tuple[float, float]


@dataclass(frozen=True)
class Report:
    """The geometry report (see :func:`report`).

    ``points`` and ``segments`` are counts; ``dropped`` the input indices of
    dropped repeated points; ``simple`` is False at a crossing, a touch or an
    overlap; ``overlap`` is True where a stretch is traced more than once (it
    lists no point: there is a stretch of them); ``inflections``
    and ``cusps`` give ``segment``, ``s`` and ``point``; ``contains_polygon``,
    ``area`` and ``orientation`` are None for an open curve; ``bbox`` is
    ``(xmin, ymin, xmax, ymax)``; ``tolerance`` the flattening's used for the
    crossings; ``segment_info`` one record per segment (:func:`segment_info`).
    ``located`` (inflections, cusps) and ``table`` hold the records' arrays;
    ``curve`` is the curve reported on.
    """

    closed: bool
    points: int
    segments: int
    dropped: tuple[int, ...]
    convex: bool
    simple: bool
    self_intersections: list[tuple[float, float]]
    overlap: bool
    contains_polygon: bool | None
    length: float
    area: float | None
    orientation: str | None
    bbox: tuple[float, float, float, float]
    tolerance: float
    located: tuple[Located, Located] = field(repr=False, compare=False)
    curve: Curve = field(repr=False, compare=False)

    @cached_property
    def table(self) -> SegmentTable:
        """:func:`segment_table` of the curve (built on first use)."""
        return segment_table(self.curve)

    @cached_property
    def inflections(self) -> list[PointInfo]:
        """Inflections: ``segment``, ``s`` and ``point`` (built on first use)."""
        return _points(self.located[0])

    @cached_property
    def cusps(self) -> list[PointInfo]:
        """Cusps: ``segment``, ``s`` and ``point`` (built on first use)."""
        return _points(self.located[1])

    @cached_property
    def segment_info(self) -> list[SegmentInfo]:
        """One record per segment (:func:`segment_info`), built on first use."""
        return records(self.table)

    def as_dict(self) -> dict[str, object]:
        """The fields as a plain ``dict`` (shallow: the values are already plain)."""
        return {name: getattr(self, name) for name in KEYS}


def _points(found: Located) -> list[PointInfo]:
    xy = found.point.tolist()
    return [
        {"segment": i, "s": s, "point": (p[0], p[1])}
        for i, s, p in zip(found.segment.tolist(), found.s.tolist(), xy, strict=True)
    ]


THREADED = 1 << 15  # segments from which the report's parts run in threads


FLAT_BUDGET = 8_000_000  # vertices of the crossing search's flattening, at the most


def crossing_tolerance(segments: Array, size: float) -> float:
    """The default flattening tolerance of the crossing search: ``1e-6 E``, coarser if need be.

    A curve whose flattening within ``1e-6 E`` would take more than
    :data:`FLAT_BUDGET` vertices (a dense scribble of a million points needs
    30 million) is flattened within the tolerance that fits the budget: piece
    counts go as ``1 / sqrt(tol)``.  The report says which (``tolerance``).
    """
    from .sample import piece_counts

    tol = DEFAULT_TOLERANCE * size
    for _ in range(8):
        total = float(piece_counts(segments, tol).sum()) + 1.0
        if total <= FLAT_BUDGET:
            break
        tol *= 1.05 * (total / FLAT_BUDGET) ** 2
    return tol


class Frame(NamedTuple):
    """What every crossing search starts from: the segments' :class:`Shape`, their
    exact box ``(xmin, ymin, xmax, ymax)`` and its diagonal, the extent ``E``."""

    shape: Shape
    box: Array
    extent: float


def frame(segments: Array) -> Frame:
    """The :class:`Frame` of ``segments`` ``(k, 4, 2)`` (trusted input).

    >>> frame(np.array([[[0, 0], [1, 0], [2, 0], [3, 4]]], dtype=float)).extent
    5.0
    """
    sh = shape_of(segments)
    box = bbox(sh)
    return Frame(sh, box, float(np.hypot(box[2] - box[0], box[3] - box[1])))


def _tolerance(tolerance: object, size: float, segments: Array) -> float:
    if tolerance is None:
        return crossing_tolerance(segments, size)
    return positive(tolerance, "tolerance")


# extents whose squares and products neither underflow nor overflow: outside, the
# report is computed on the curve moved to its first point and scaled by a power of two
_UNIT_RANGE = (2.0**-200, 2.0**200)


def _rescaled(curve: Curve, tolerance: float | None, size: float) -> Report:
    """The report of a very small or very large curve, computed at unit size.

    NB: scaling by ``2^k`` is exact, so the decisions (convex, simple,
    orientation, contains) are those of the curve at unit size: a triangle of
    1e-170 is the triangle of 1 (its area would underflow otherwise).
    """
    k = -math.frexp(size)[1]
    origin = curve.segments[0, 0].copy()

    def down(xy: Array) -> Array:
        out: Array = np.ldexp(xy - origin, k)
        return out

    def up(xy: Array) -> Array:
        out: Array = np.ldexp(np.asarray(xy, dtype=np.float64), -k) + origin
        return out

    unit = replace(curve, segments=down(curve.segments), points=down(curve.points))
    r = report(unit, tolerance=None if tolerance is None else math.ldexp(float(tolerance), k))
    crossings = up(np.array(r.self_intersections).reshape(-1, 2))
    box = up(np.array(r.bbox).reshape(2, 2)).ravel()
    bends, stops = (found._replace(point=up(found.point)) for found in r.located)
    return replace(
        r,
        self_intersections=[(x, y) for x, y in crossings.tolist()],
        length=math.ldexp(r.length, -k),
        area=None if r.area is None else math.ldexp(r.area, -2 * k),
        bbox=(float(box[0]), float(box[1]), float(box[2]), float(box[3])),
        tolerance=math.ldexp(r.tolerance, -k),
        located=(bends, stops),
        curve=curve,
    )


def report(curve: Curve, *, tolerance: float | None = None) -> Report:
    """The geometry report of ``curve``.

    ``tolerance`` is the flattening's for the self-intersection search
    (default ``1e-6`` of the bounding box diagonal).

    >>> from spline import build
    >>> r = report(build([[1, 0], [0, 1], [-1, 0], [0, -1]], closed=True))  # 4 parabolas
    >>> r.convex, r.simple, r.contains_polygon, r.orientation, round(r.area, 6)
    (True, True, True, 'counterclockwise', 3.333333)
    """
    if not isinstance(curve, Curve):
        raise SplineError(f"`curve` must be a spline.Curve, got {type(curve).__name__}")
    seg, closed = curve.segments, curve.closed
    sh, box, size = frame(seg)
    if size > 0 and not _UNIT_RANGE[0] <= size <= _UNIT_RANGE[1]:
        return _rescaled(curve, tolerance, size)
    tol = _tolerance(tolerance, size, seg)

    def crossing() -> tuple[Crossings, float | None, bool | None]:
        found = self_intersections(seg, closed, tol, size, shape=sh)
        simple = len(found.point) == 0 and not found.overlap
        area = signed_area(sh) if closed else None
        contains = None
        if closed:
            contains = contains_polygon(
                seg, curve.points, simple=simple, tolerance=tol, shape=sh, area=area
            )
        return found, area, contains

    parts = [crossing, lambda: shape_length(sh), lambda: special_points(sh)]
    (found, area, contains), length, special = concurrently(parts, worth=len(seg) >= THREADED)
    simple = len(found.point) == 0 and not found.overlap
    orientation = None if area is None else "counterclockwise" if area >= 0 else "clockwise"
    return Report(
        closed=closed,
        points=len(curve.points),
        segments=len(seg),
        dropped=curve.dropped,
        convex=convex(sh, closed, special),
        simple=simple,
        self_intersections=[(x, y) for x, y in found.point.tolist()],
        overlap=bool(found.overlap),
        contains_polygon=contains,
        length=length,
        area=None if area is None else abs(area),
        orientation=orientation,
        bbox=(float(box[0]), float(box[1]), float(box[2]), float(box[3])),
        tolerance=tol,
        located=special,
        curve=curve,
    )


class SetFrame(NamedTuple):
    """What :func:`reports` needs of a set of curves before it looks at them: all their
    ``segments`` and ``offsets``, their shape, boxes and extents, each curve's crossing
    tolerance, and which curves are reported ``alone`` (no extent, or too small or large
    to square)."""

    segments: Array
    offsets: Index
    shape: Shape
    boxes: Array
    extent: Array
    tolerance: Array
    alone: NDArray[np.bool_]


def set_frame(curves: Sequence[Curve], tolerance: float | None = None) -> SetFrame:
    """The :class:`SetFrame` of ``curves`` (at least one): each curve's tolerance is
    :func:`report`'s for it alone (``tolerance``, else its own default)."""
    from .analysis.bounds import bboxes
    from .sample import piece_counts

    m = len(curves)
    tol_given = None if tolerance is None else positive(tolerance, "tolerance")
    offsets = offsets_of([len(c.segments) for c in curves])
    seg = np.concatenate([c.segments for c in curves])
    sh = shape_of(seg)
    boxes = bboxes(seg, offsets)
    extent = np.hypot(boxes[:, 2] - boxes[:, 0], boxes[:, 3] - boxes[:, 1])
    alone = (extent <= 0) | ~((extent >= _UNIT_RANGE[0]) & (extent <= _UNIT_RANGE[1]))
    if tol_given is not None:
        tol = np.full(m, tol_given)
    else:
        tol = DEFAULT_TOLERANCE * extent
        each = piece_counts(seg, np.repeat(tol, np.diff(offsets)))
        flat = np.add.reduceat(each, offsets[:-1]) + 1.0
        for c in np.flatnonzero(~alone & ~(flat <= FLAT_BUDGET)).tolist():
            tol[c] = crossing_tolerance(curves[c].segments, float(extent[c]))
    return SetFrame(seg, offsets, sh, boxes, extent, tol, alone)


def reports(curves: Sequence[Curve], *, tolerance: float | None = None) -> list[Report]:
    """The :func:`report` of each of ``curves``, computed over the whole set at once.

    Curve by curve the same report as :func:`report` of that curve alone: the
    same tolerance (each curve's own default unless ``tolerance`` is given),
    the same crossings, lengths, boxes and decisions.  The self-intersection
    search, the boxes, the lengths and the inflections each run once over
    every segment of the set (:func:`spline.analysis.crossings.search_set`), and
    so do convexity, areas and containment (reductions over the offsets; only
    the closed curves that GEOS must judge are flattened one by one); what is
    left per curve is bookkeeping.  A curve of no extent, or one too
    small or too large to square, is reported alone, as :func:`report` does.

    >>> from spline import build
    >>> both = reports([build([[0, 0], [2, 0], [2, 2], [0, 2]], closed=True),
    ...                 build([[1, 1], [2, 0], [1, -1], [-1, 1], [-2, 0], [-1, -1]], closed=True)])
    >>> [(r.simple, len(r.self_intersections)) for r in both]
    [(True, 0), (False, 1)]
    """
    from .analysis.crossings import search_set
    from .length import shape_lengths

    for given in curves:
        if not isinstance(given, Curve):
            raise SplineError(
                f"`curves` must hold spline.Curve objects, got {type(given).__name__}"
            )
    m = len(curves)
    if m == 0:
        return []
    seg, offsets, sh, boxes, extent, tol, alone = set_frame(curves, tolerance)
    together = np.flatnonzero(~alone)
    out: list[Report | None] = [None] * m
    for c in np.flatnonzero(alone).tolist():
        out[c] = report(curves[c], tolerance=tolerance)
    if not len(together):
        return [r for r in out if r is not None]
    if len(together) < m:  # the rest, as a set of their own
        keep = [curves[c] for c in together.tolist()]
        for c, r in zip(together.tolist(), reports(keep, tolerance=tolerance), strict=True):
            out[c] = r
        return [r for r in out if r is not None]
    closed = np.array([c.closed for c in curves])

    def crossing() -> Any:
        return search_set(seg, offsets, closed, tol, extent, shape=sh)

    def special() -> tuple[Located, Located]:
        return special_points(sh)

    parts = [crossing, lambda: shape_lengths(sh, offsets), special]
    found, length, (bends, stops) = concurrently(parts, worth=len(seg) >= THREADED)
    starts = offsets[:-1]
    split_bends = np.searchsorted(bends.segment, offsets)
    split_stops = np.searchsorted(stops.segment, offsets)
    special_count = np.diff(split_bends) + np.diff(split_stops)
    convexity = convex_each(sh, offsets, closed, special_count).tolist()
    areas = signed_areas(sh, offsets).tolist()
    contained = _contained(curves, seg, sh, offsets, closed, found, tol, np.array(areas)).tolist()
    reported: list[Report] = []
    for c, curve in enumerate(curves):
        a, b = int(offsets[c]), int(offsets[c + 1])
        own = found.one(c)
        simple = len(own.point) == 0 and not own.overlap
        here = []
        for f, cut in ((bends, split_bends), (stops, split_stops)):
            at = slice(int(cut[c]), int(cut[c + 1]))
            here.append(Located(f.segment[at] - starts[c], f.s[at], f.point[at]))
        located = (here[0], here[1])
        area = areas[c] if curve.closed else None
        contains = contained[c] if curve.closed else None
        orientation = None if area is None else "counterclockwise" if area >= 0 else "clockwise"
        box = boxes[c]
        reported.append(Report(
            closed=curve.closed,
            points=len(curve.points),
            segments=b - a,
            dropped=curve.dropped,
            convex=convexity[c],
            simple=simple,
            self_intersections=[(x, y) for x, y in own.point.tolist()],
            overlap=bool(own.overlap),
            contains_polygon=contains,
            length=float(length[c]),
            area=None if area is None else abs(area),
            orientation=orientation,
            bbox=(float(box[0]), float(box[1]), float(box[2]), float(box[3])),
            tolerance=float(tol[c]),
            located=located,
            curve=curve,
        ))  # fmt: skip
    return reported


def _contained(
    curves: Sequence[Curve], seg: Array, sh: Shape, offsets: Index, closed: NDArray[np.bool_],
    found: Any, tol: Array, areas: Array,
) -> NDArray[np.bool_]:  # fmt: skip
    """Per curve of a set, whether it is closed and its region holds its control polygon
    (:func:`spline.region.contains_each` of the closed ones, at once)."""
    out = np.zeros(len(curves), dtype=bool)
    shut = np.flatnonzero(closed)
    if not len(shut):
        return out
    sizes = np.diff(offsets)[shut]
    own = offsets_of(sizes)
    if len(shut) == len(curves):
        part_seg, part = seg, sh
    else:
        rows = np.repeat(offsets[shut] - own[:-1], sizes) + np.arange(int(own[-1]))
        part_seg = seg[rows]
        part = sh.take(rows)
    simple = (np.diff(found.offsets) == 0) & ~found.overlap
    points = np.concatenate([curves[c].points for c in shut.tolist()])
    out[shut] = contains_each(part_seg, part, own, points, simple[shut], tol[shut], areas[shut])
    return out


def set_tolerance(curves: Sequence[Curve]) -> float:
    """The default flattening tolerance of a set's searches: ``1e-6`` of the diagonal of the
    union of the curves' boxes, coarser when that flattening would pass :data:`FLAT_BUDGET`
    vertices (a set of one point: 1)."""
    size = set_extent(curves)
    if size <= 0:
        return 1.0
    return crossing_tolerance(np.concatenate([c.segments for c in curves]), size)


def set_extent(curves: Sequence[Curve]) -> float:
    """The diagonal of the union of the curves' exact boxes (one pass over the set)."""
    return union_extent(curve_boxes(curves))


def curve_boxes(curves: Sequence[Curve]) -> Array:
    """Each curve's exact box ``(m, 4)``, in one pass over the set."""
    from .analysis.bounds import bboxes

    offsets = offsets_of([len(c.segments) for c in curves])
    out: Array = bboxes(np.concatenate([c.segments for c in curves]), offsets)
    return out


def union_extent(boxes: Array) -> float:
    """The diagonal of the union of boxes ``(m, 4)``."""
    lo, hi = boxes[:, :2].min(axis=0), boxes[:, 2:].max(axis=0)
    return float(np.hypot(*(hi - lo)))


def between(curves: Sequence[Curve], *, tolerance: float | None = None) -> list[Between]:
    """The pairs of ``curves`` that cross or touch each other, and where
    (:mod:`spline.analysis.crossings.between`).

    ``tolerance`` is the flattening's (default :func:`set_tolerance`); two curves
    closer than twice it, scaled from the set's extent to the diagonal of the pair's own
    boxes, touch.

    >>> from spline import build
    >>> a = build([[0, 0], [2, 0], [2, 2], [0, 2]], closed=True)
    >>> b = build([[1, 1], [3, 1], [3, 3], [1, 3]], closed=True)
    >>> [(f.first, f.second, len(f.points)) for f in between([a, b, build([[9, 9], [9, 10]])])]
    [(0, 1, 2)]
    """
    from .analysis.crossings.between import between as search

    for c in curves:
        if not isinstance(c, Curve):
            raise SplineError(f"`curves` must hold spline.Curve objects, got {type(c).__name__}")
    if len(curves) < 2:
        return []
    size = set_extent(curves)
    tol = set_tolerance(curves) if tolerance is None else positive(tolerance, "tolerance")
    return search([c.segments for c in curves], tol, size)


def polygon_problem(
    curves: Sequence[Curve], parts: Sequence[int], exterior: Sequence[bool], *,
    tolerance: float | None = None,
) -> str | None:  # fmt: skip
    """Why the polygon whose rings are these closed ``curves`` is not valid, or None: their
    flattenings (within ``tolerance``, default :func:`set_tolerance`) judged by GEOS as a
    Polygon or MultiPolygon (``parts`` numbers each ring's polygon, ``exterior`` marks its
    outline): rings that cross, a hole outside its outline, nested holes or shells.

    >>> from spline import build
    >>> square = build([[0, 0], [4, 0], [4, 4], [0, 4]], closed=True)
    >>> far = build([[9, 9], [9, 10], [10, 10]], closed=True)
    >>> polygon_problem([square, far], [0, 0], [True, False])
    'Hole lies outside shell'
    """
    return polygon_problems([curves], [parts], [exterior], tolerance=tolerance)[0]


def polygon_problems(
    polygons: Sequence[Sequence[Curve]], parts: Sequence[Sequence[int]],
    exterior: Sequence[Sequence[bool]], *, tolerance: float | None = None,
) -> list[str | None]:  # fmt: skip
    """:func:`polygon_problem` of each polygon (its rings, with their parts and outlines), all
    at once: each polygon's rings flattened within its own tolerance (the
    :func:`set_tolerance` of its rings unless ``tolerance`` is given), the polygons taken
    in groups of about ``_POLYGON_VERTICES`` vertices (bounded memory), each group
    flattened in one pass and judged by GEOS in one call
    (:func:`spline.analysis.crossings.between.polygon_problems`).

    >>> from spline import build
    >>> square = build([[0, 0], [4, 0], [4, 4], [0, 4]], closed=True)
    >>> far = build([[9, 9], [9, 10], [10, 10]], closed=True)
    >>> polygon_problems([[square, far], [square]], [[0, 0], [0]], [[True, False], [True]])
    ['Hole lies outside shell', None]
    """
    from .analysis.bounds import bboxes
    from .analysis.crossings.between import polygon_problems as judged
    from .analysis.crossings.outline import outlines
    from .analysis.crossings.outline import piece_counts as outline_counts
    from .sample import piece_counts

    rings = [c for curves in polygons for c in curves]
    m = len(polygons)
    if not (len(parts) == len(exterior) == m):
        raise SplineError("`parts` and `exterior` need one entry per polygon")
    for u, curves in enumerate(polygons):
        if not len(curves):
            raise SplineError(f"polygon {u} has no rings")
        if not (len(parts[u]) == len(exterior[u]) == len(curves)):
            raise SplineError(f"polygon {u}: `parts` and `exterior` need one entry per ring")
        for c in curves:
            if not isinstance(c, Curve):
                raise SplineError(f"polygon {u}: rings must be spline.Curve objects, got "
                                  f"{type(c).__name__}")  # fmt: skip
    if not m:
        return []
    unit = np.repeat(np.arange(m), [len(curves) for curves in polygons])
    ring_of = offsets_of([len(curves) for curves in polygons])  # each polygon's first ring
    ring_offsets = offsets_of([len(c.segments) for c in rings])
    seg = np.concatenate([c.segments for c in rings])
    per_ring = np.diff(ring_offsets)
    if tolerance is not None:
        tol = np.full(m, positive(tolerance, "tolerance"))
    else:  # set_tolerance of each polygon's rings
        box = bboxes(seg, ring_offsets)
        lo = np.column_stack([np.minimum.reduceat(box[:, k], ring_of[:-1]) for k in (0, 1)])
        hi = np.column_stack([np.maximum.reduceat(box[:, k], ring_of[:-1]) for k in (2, 3)])
        size = np.hypot(*(hi - lo).T)
        tol = np.where(size > 0, DEFAULT_TOLERANCE * size, 1.0)
        own = np.repeat(tol[unit], per_ring)
        total = np.bincount(np.repeat(unit, per_ring), piece_counts(seg, own), minlength=m) + 1.0
        for u in np.flatnonzero((size > 0) & ~(total <= FLAT_BUDGET)).tolist():
            mine = np.concatenate([c.segments for c in polygons[u]])
            tol[u] = crossing_tolerance(mine, float(size[u]))
    sh = shape_of(seg)
    own = np.repeat(tol[unit], per_ring)
    vertices = np.bincount(np.repeat(unit, per_ring), outline_counts(sh.x, sh.y, own), m)
    group = ((np.cumsum(vertices) - vertices) // _POLYGON_VERTICES).astype(np.intp)
    cuts = np.concatenate([[0], np.flatnonzero(np.diff(group)) + 1, [m]]).tolist()
    flat_parts = np.array([p for ps in parts for p in ps], dtype=np.int64)
    flat_outline = np.array([e for es in exterior for e in es], dtype=bool)
    out: list[str | None] = []
    for u0, u1 in zip(cuts[:-1], cuts[1:], strict=True):  # about a million vertices at a time
        r0, r1 = int(ring_of[u0]), int(ring_of[u1])
        a, b = int(ring_offsets[r0]), int(ring_offsets[r1])
        line, at = outlines(sh.x[:, a:b], sh.y[:, a:b], own[a:b], ring_offsets[r0 : r1 + 1] - a,
                            where=False)  # fmt: skip
        points = [line.points[i:j] for i, j in zip(at[:-1].tolist(), at[1:].tolist(), strict=True)]
        out += judged(points, unit[r0:r1] - u0, flat_parts[r0:r1], flat_outline[r0:r1], u1 - u0)
    return out


_POLYGON_VERTICES = 1 << 20  # flattening vertices of the polygons judged together
