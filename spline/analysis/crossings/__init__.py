"""Self-intersections of a curve of Bezier segments; the one home of shapely.

Notation: ``p`` control points ``(k, 4, 2)`` (``segments``), ``s`` and ``u``
the parameters of the two branches through a crossing, ``g = i + s`` a point's
global parameter on segment ``i``, ``E`` the curve's extent (its bounding
box diagonal), ``tol`` the flattening tolerance.

Method (about ``(n + m) log n`` for ``n`` segments and ``m`` candidate pairs):

1. loops inside one segment are solved in closed form (:mod:`.loops`);
2. the curve is flattened within ``GATE tol`` (:func:`.outline.outline`) and
   one ``shapely.LineString`` asks ``is_simple``; when it is, the flattening
   within ``tol`` asks again, and when that is simple too no pairs are looked
   at (a simple curve costs two flattenings and two GEOS tests, the first of
   about ``GATE ** -0.5`` the vertices).  A curve whose coarse flattening
   crosses itself goes to the pairs without asking GEOS of its fine
   flattening: where that one would have called it simple, the pairs decide
   instead (no answer changed on 3,000 random walks with near-duplicate
   points, 1,500 hairpins and 1,500 shallow crossings); that flattening is
   still made, for whether it turns back (below), which the coarse one, cut
   at other places, does not tell.  A long coarse flattening is asked in runs of
   ``_CHUNK`` edges first (:func:`_gate`): GEOS pays a whole line that
   crosses itself about its crossings, a run about its share.  On 10,000
   random walks of 20 points, most of which cross themselves, the gate went
   from 3.5 s to 1.9 s, on one walk of 200,000 points from 1.7 s to 0.43 s,
   the same answers;
3. segments equal to an earlier one, either way round, are an overlap and
   are left out of the pairs (:mod:`.retrace`): a stretch traced ``r`` times
   costs what it costs once; a straight segment turning back, and two edges
   of the flattening running back over each other, are overlaps too;
4. every other segment is cut into coarse pieces, as straight as the curve about
   it is crowded, no finer than the flattening
   (:func:`spline.analysis.crossings.pieces.coarse_counts`),
   each with the exact bound ``e`` of its distance from its chord: the piece
   lies in the capsule of radius ``e`` about its chord;
5. one ``shapely.STRtree`` of the capsules' boxes, queried in blocks, gives
   the pairs of pieces of different segments whose capsules meet (boxes, then
   a side test, then the exact distance of the chords);
6. those pairs are halved until they are apart (their capsules, or their
   control polygons, do not meet), on one monotone arc through a joint,
   transversal with meeting chords and straight (at most one crossing, one
   Newton start), or within ``GRAZE tol`` with meeting chords (parallel
   meeting chords, an overlap: within ``tol``)
   (:mod:`spline.analysis.crossings.subdivide`);
7. Newton's method on ``B_i(s) - B_j(u) = 0`` from every start
   (:mod:`spline.analysis.crossings.refine`: vectorised; a branch leaving its segment moves to
   the next one), accepted at a residual below ``RESIDUAL * E``.

:func:`search_again` reuses the starts of pairs of unchanged segments and
searches the pairs with a changed one: the same answer as a whole search.

:func:`search_set` runs these steps once over every segment of a set of
curves (:mod:`.layout` gives each segment its curve, and each pair its
curve's neighbours, wrap, tolerance and slack): one flattening of all curves
and one vectorised ``is_simple``, one tree of the pieces of the curves whose
flattening crosses itself (boxes at their place, so that pieces of two
curves meet only where the curves do, and are then dropped), one Newton
pass.  Curve by curve the answer is that curve's own search, bit for bit (a
test on every sample and random sets).  Memory stays bounded: the gate takes
the curves in groups of about ``_VERTICES`` flattening vertices, and the rest
of the search whole groups of about ``_SEGMENTS`` segments at a time (each
round of halving costs a few dozen numpy calls whatever its size: on 10,000
random walks of 20 points, batches of 16,384 segments instead of the gate's
40 groups took 12% less time, the same answers).  Crossings between curves
are :mod:`.between`'s.

Neighbouring segments share an end point and adjacent edges a vertex: pairs
converging to the same global parameter (within ``1e-9``) are the same point,
not a crossing, and so is a branch that Newton moves onto the other's segment
(a loop there is step 1's).  Nor is a meeting of two neighbouring segments within
``JOINT * E`` of their joint and ``1e-3`` of it in both parameters: at a kink
turning back (a zero tangent between opposite chords) the branches leave the
joint tangent to each other, closer than rounding can separate.  Crossings
closer than ``MERGE * E`` merge (a triple point is one point), and so do two
closer than how well they are placed (:mod:`spline.analysis.crossings.merge`).

Each segment has its own tolerance, ``tol`` but beside a short segment
(:func:`.layout.localised`: an eighth of the shortest chord of it and its
neighbours, at least ``tol / 1024``), which the gate's flattenings, the pieces
and the pairs (the finer of their two) use: a point repeated within less than
``tol`` (a GPS receiver standing still) makes a segment whose hook can loop
through its joints at its own size.  A flattening cannot show a loop inside
the two edges that meet at a joint: where the arc through a joint is not
monotone there (:func:`.subdivide.curled`), the pair of its two segments is
halved, and a start sends the curve to the pairs; and pieces
that meet at their joint and are not on a monotone arc are halved on to
``GRAZE`` of their tolerance, as grazing ones are.  On 1,000 random walks of
12 steps with one point repeated within 1e-9 to 1e-3 of it, 30 looped where
``simple`` said they did not, against shapely on a flattening within 1e-12 of
their size; now none does (their search went from 10 s to 18 s in all).

Limits: a loop through a joint is found when the pieces, halved to their
tolerance (a quarter of it for neighbouring segments, ``GRAZE`` of that where
they curl), cross there, so one smaller than about ``tol / 1024`` can be
missed; loops inside a segment are found at any size above the floor of
:func:`.loops.loops` (``CUSP`` of the curve's size, and a few units in the
last place of its coordinates: below it a loop is a cusp, its discriminant
rounding).  A tangential touch is found when the pieces within ``tol`` touch or
cross there (Newton then converges linearly); a near miss closer than ``tol``
whose pieces cross is rejected by Newton.  Two crossings of strands that keep
within the slack ``NEAR E`` of each other between them (a lens thinner than
the slack, whose pieces are taken as one line) may be found as one or two as
the pieces fall (on a noisy circle of 100,000 points, 1 of 38,979 went as
``SPACE`` of :mod:`.pieces` went from 0.1 to 0.2).  A crossing at a grazing
angle is found however the pieces are cut (two in a lens shorter than a piece
too: the pieces go on to ``GRAZE tol``), and is placed only to about
``RESIDUAL * E / a`` along the branches at an angle ``a``.  An overlap (a
stretch traced twice: a segment repeated, a straight segment turning back,
collinear pieces, branches meeting with the same tangent and curvature) gives
``overlap=True`` and no points for it (a start from parallel chords where Newton
fails is one only when the two branches stay within the slack over a tolerance of
arc either side of it, :func:`_run_together`: a hairpin whose strands graze within
the tolerance is not); when two curved stretches overlap
without being equal segments their pieces are halved to ``GRAZE tol`` all
along, which costs their length over the square root of that.  The pairs are
found by boxes: where many long pieces run nearly parallel closer than their
length (a dense hatch), the boxes meet far more often than the curve crosses
(the count is about the hatch's length over its spacing), and so does the
work.  An open curve whose end returns to its start (within ``1e-9 E``) touches
itself there.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Sequence
from typing import Any, NamedTuple

import numpy as np
from numpy.typing import NDArray

from ...bezier import power
from ...parallel import pipelined
from ...points import Array, Index
from ..inflection import reversals
from ..shape import Shape, as_shape
from .layout import Layout, layout, localised, one
from .loops import CUSP, loops
from .merge import merged
from .outline import outlines, piece_counts, turns_back_each
from .pairs import Pairs, Pieces, near_pairs, ordered, pieces_of
from .pieces import coarse_counts
from .refine import NEAR, osculating, refine, refine_in, trivial
from .retrace import duplicates
from .subdivide import Starts, curled, joined, starts
from .turning import turned as turns_back_where

__all__ = [
    "Crossings", "Search", "SetCrossings", "loops", "polygon_simple", "polygons_simple", "refine",
    "region_covers", "regions_cover", "search", "search_again", "search_set", "self_intersections",
]  # fmt: skip

_QUERY = 1 << 12  # boxes per query of the tree: bounded memory
_ASK = 1 << 15  # pieces whose pairs are found and halved together
_VERTICES = 1 << 20  # flattening vertices of the curves of a set gated together
_SEGMENTS = 1 << 14  # segments of the curves of a set whose pairs are searched together
_SLAB = 1 << 17  # pieces asked of one box tree: more go slab by slab (bounded memory)
GATE = 64.0  # the coarse gate's flattening tolerance over the search's (:func:`_lines`)
_CHUNK = 1 << 12  # edges per run of a long coarse flattening asked of GEOS first

Mask = NDArray[np.bool_]
Progress = Callable[[float], None] | None


class Crossings(NamedTuple):
    """Self-intersections: ``point`` ``(m, 2)``, branches ``(first, s)`` and ``(second, u)``."""

    point: Array
    first: Index
    s: Array
    second: Index
    u: Array
    overlap: bool


class SetCrossings(NamedTuple):
    """Self-intersections of each curve of a set, curve after curve: ``point`` ``(n, 2)``,
    its ``curve``, branches ``(first, s)`` and ``(second, u)`` (segment indices within the
    curve), ``offsets`` ``(m + 1,)`` (curve ``c`` owns rows ``offsets[c]:offsets[c + 1]``) and
    ``overlap`` ``(m,)``."""

    point: Array
    curve: Index
    first: Index
    s: Array
    second: Index
    u: Array
    offsets: Index
    overlap: Mask

    def one(self, c: int) -> Crossings:
        """The :class:`Crossings` of curve ``c``."""
        at = slice(int(self.offsets[c]), int(self.offsets[c + 1]))
        return Crossings(self.point[at], self.first[at], self.s[at], self.second[at],
                         self.u[at], bool(self.overlap[c]))  # fmt: skip


class Search(NamedTuple):
    """A finished search and what :func:`search_again` reuses: the segments (not copied:
    do not change them) and Newton starts."""

    crossings: Crossings
    segments: Array
    closed: bool
    tolerance: float
    extent: float
    used: Mask
    starts: Starts
    # the pieces' tree, its pieces, segments changed since, each segment's count of pieces
    # and its own tolerance
    tree: tuple[Any, Any, Mask, Index, Array] | None


def _corners(g: Pieces, eps: Array, shift: Array | None = None) -> tuple[Array, Array]:
    """The boxes ``(lo, hi)`` of the pieces' capsules, grown by ``eps / 2`` (each piece's).

    ``shift`` ``(q, 2)``: each piece's curve's first point, for the boxes of a set of curves,
    which must meet only where their curves do (the pieces are relative to their own
    curve's first point); the boxes then grow by a few units in the last place of the shift
    as well, so that the pairs the tree gives include all those of each curve alone.
    """
    grow = (g.e + 0.5 * eps)[:, None]
    lo, hi = np.minimum(g.p0, g.p1) - grow, np.maximum(g.p0, g.p1) + grow
    if shift is not None:
        slack = 8.0 * np.spacing(np.abs(shift) + np.abs(lo) + np.abs(hi))
        lo, hi = lo + shift - slack, hi + shift + slack
    return lo, hi


def _diagonals(lo: Array, hi: Array) -> Any:
    """Boxes as the diagonals from ``lo`` to ``hi`` (the tree sees envelopes only; two
    points weigh less than a polygon)."""
    import shapely

    return shapely.linestrings(np.stack([lo, hi], axis=1))


def _boxes(g: Pieces, eps: Array, shift: Array | None = None) -> Any:
    """:func:`_corners` as :func:`_diagonals`."""
    return _diagonals(*_corners(g, eps, shift))


def _tree(boxes: Any) -> Any:
    import shapely

    return shapely.STRtree(boxes)


def _query(
    tree: Any, g: Pieces, boxes: Any, ask: Index, h: Pieces, skip: Mask, lay: Layout
) -> tuple[Index, Index]:
    """:func:`.pairs.near_pairs` of the pieces ``ask`` of ``h`` and those of ``g`` in
    ``tree``, asked ``_QUERY`` boxes at a time."""
    found = [(np.zeros(0, dtype=np.intp), np.zeros(0, dtype=np.intp))]
    for first in range(0, len(ask), _QUERY):
        chunk = ask[first : first + _QUERY]
        at, r = tree.query(boxes[chunk])
        found.append(near_pairs(h, chunk[at], g, r, skip, lay))
    return np.concatenate([f[0] for f in found]), np.concatenate([f[1] for f in found])


class _Lines(NamedTuple):
    """Of the curves' flattenings (relative to each curve's first point): which GEOS calls
    simple, and which turn back over themselves (:func:`.outline.turns_back`)."""

    simple: Mask
    turned: Mask


def _lines(sh: Shape, origin: Array, lay: Layout, offsets: Index) -> _Lines:
    """The gate (module notes, step 2), coarse first: every curve is flattened within
    ``GATE tol`` and asked ``is_simple``; only those GEOS calls simple are asked again of
    their flattening within ``tol``, which decides, unless at a joint that may curl
    inside the two edges that meet there (:func:`.subdivide.curled`), which no
    flattening shows, the two segments give a start (:func:`_joint_starts`): then the
    pairs decide that curve.  Whether a flattening turns back is
    always the fine one's: the coarse one's cut at other places (an S-shaped segment cut
    in two has its middle on its chord, and turns back there when it overshoots); of a
    curve that goes on to the pairs it is asked of the stretches where it can
    (:mod:`.turning`), with the same answer."""
    x, y = sh.x - origin[:, 0], sh.y - origin[:, 1]  # each segment's curve's first point
    tol = lay.own_tol
    coarse = _gate(x, y, GATE * tol, offsets, lay.closed, chunked=True).simple
    count = np.diff(offsets)
    simple, turned = np.zeros(len(count), dtype=bool), np.zeros(len(count), dtype=bool)
    pieces = piece_counts(x, y, tol)
    at = np.flatnonzero(coarse)
    if len(at):
        if len(at) == len(count):
            mine: Mask | slice = slice(None)
            sub = offsets
        else:
            mine = np.repeat(coarse, count)
            sub = np.zeros(len(at) + 1, dtype=np.intp)
            np.cumsum(count[at], out=sub[1:])
        fine = _gate(x[:, mine], y[:, mine], tol[mine], sub, lay.closed[at])
        simple[at], turned[at] = fine.simple, fine.turned
    if not coarse.all():  # the rest go to the pairs: only where they may turn back
        turned |= turns_back_where(x, y, lay, pieces, ~coarse)
    if simple.any():  # a loop inside the two edges at a joint: no flattening shows it
        at = np.flatnonzero(curled(x, y, lay, pieces) & simple[lay.curve])
        if len(at):
            simple[lay.curve[at[_joint_starts(x, y, lay, at)]]] = False
    return _Lines(simple, turned)


def _joint_starts(x: Array, y: Array, lay: Layout, at: Index) -> Mask:
    """Whether the pair of segment ``at`` and the next one on its curve (round a closed
    curve) gives a Newton start (:func:`.subdivide.starts`): for a joint that
    :func:`.subdivide.curled` could not call simple, where a loop through it would be
    found; a joint with none is simple, and its curve is left to the gate."""
    c = lay.curve[at]
    last = lay.start[c] + lay.k[c] - 1
    nxt = np.where(at < last, at + 1, lay.start[c])
    i, j = np.minimum(at, nxt), np.maximum(at, nxt)
    seg = np.stack([x.T, y.T], axis=-1)
    zero, one_ = np.zeros(len(at)), np.ones(len(at))
    found = starts(power(seg), seg, lay, (i, zero, one_, j, zero, one_))
    k = np.int64(len(seg))
    out: Mask = np.isin(i * k + j, found.i.astype(np.int64) * k + found.j)
    return out


def _gate(
    x: Array, y: Array, tol: Array, offsets: Index, closed: Mask, *, chunked: bool = False
) -> _Lines:
    """The flattening within ``tol`` (each segment's) of each curve of rows ``x``, ``y``:
    whether GEOS calls it simple, and whether it turns back.

    ``chunked`` asks GEOS of runs of ``_CHUNK`` edges of the long flattenings first: a
    run that crosses itself is a crossing of the whole, and GEOS tests a run in about
    its own share of the time, where a whole line that crosses itself costs it about
    its crossings (the coarse gate of a random walk of 200,000 points, flattening
    included: 1.28 s whole, 0.21 s by runs); only the lines whose runs are all simple
    are tested whole.
    """
    import shapely

    line, at = outlines(x, y, tol, offsets, where=False)
    turned = turns_back_each(line.points, at, closed)
    count = np.diff(at)
    simple = np.ones(len(count), dtype=bool)
    some = np.flatnonzero(count >= 2)
    if chunked:
        crossed = _runs_crossed(line.points, at, count)
        simple[crossed] = False
        some = some[~crossed[some]]
    # GEOS holds its own copy of the vertices: ours are let go before it tests them
    if len(some) == 1:  # one curve: no copy of its vertices into a ragged array
        c = int(some[0])
        geometry = shapely.LineString(line.points[at[c] : at[c + 1]])
        del line
        simple[c] = geometry.is_simple
    elif len(some):
        if len(some) == len(count):
            points = line.points
        else:  # the vertices of the curves asked
            owner = np.repeat(np.arange(len(count)), count)
            wanted = np.zeros(len(count), dtype=bool)
            wanted[some] = True
            points = line.points[wanted[owner]]
            del owner
        ends = np.concatenate([[0], np.cumsum(count[some])])
        geometries = shapely.from_ragged_array(shapely.GeometryType.LINESTRING, points, (ends,))
        del line, points
        simple[some] = shapely.is_simple(geometries)
    return _Lines(simple, turned)


def _runs_crossed(points: Array, at: Index, count: Index) -> Mask:
    """The flattenings (vertices ``points[at[c]:at[c + 1]]``) of more than ``2 _CHUNK``
    vertices that have a run of ``_CHUNK`` consecutive edges GEOS calls not simple."""
    import shapely

    long = np.flatnonzero(count > 2 * _CHUNK)
    out: Mask = np.zeros(len(count), dtype=bool)
    if not len(long):
        return out
    edges = count[long] - 1
    runs = -(-edges // _CHUNK)  # runs per curve
    owner = np.repeat(np.arange(len(long)), runs)
    rank = np.arange(len(owner)) - np.repeat(np.cumsum(runs) - runs, runs)
    first = at[long][owner] + rank * _CHUNK  # each run's first vertex
    last = np.minimum(first + _CHUNK, at[long][owner] + count[long][owner] - 1)
    size = last - first + 1
    index = np.repeat(first - (np.cumsum(size) - size), size) + np.arange(int(size.sum()))
    ends = np.concatenate([[0], np.cumsum(size)])
    lines = shapely.from_ragged_array(shapely.GeometryType.LINESTRING, points[index], (ends,))
    fine = shapely.is_simple(lines)
    out[long] = ~np.logical_and.reduceat(fine, np.cumsum(runs) - runs)
    return out


def _finish(relative: Array, lay: Layout, lines: _Lines, sh: Shape, used: Mask,
            st: Starts) -> SetCrossings:  # fmt: skip
    """Crossings from the Newton starts, the loops and the overlaps seen without pairs
    (relative to each curve's first point)."""
    m = len(lay.start)
    order = np.lexsort((st.u, st.j, st.s, st.i))  # the same order however the starts came
    i, si, j, uj, ok = refine_in(relative, lay, st.i[order], st.s[order], st.j[order],
                                 st.u[order])  # fmt: skip
    # a branch that Newton moved onto the other's segment: loops() has that segment's own
    keep = ok & (i != j) & ~trivial(relative, lay, i, si, j, uj)
    same = osculating(relative, i, si, j, uj, lay.extent[lay.curve[i]])
    overlap = np.zeros(m, dtype=bool)
    # a start from parallel chords where Newton fails: an overlap when the two branches run
    # together (a stretch traced twice), not when they only graze within the tolerance
    failed = np.flatnonzero(~ok & st.parallel[order])
    together = _run_together(relative, lay, st.i[order][failed], st.s[order][failed],
                             st.j[order][failed])  # fmt: skip
    overlap[lay.curve[st.i[order][failed[together]]]] = True
    overlap[lay.curve[i[keep & same]]] = True
    keep &= ~same
    overlap[lay.curve[reversals(sh) | ~used]] = True
    overlap |= lines.turned
    li, ls, lu = loops(sh, CUSP * lay.extent[lay.curve])
    parts = [(li, ls, li, lu), (i[keep], si[keep], j[keep], uj[keep])]
    last = lay.start + lay.k - 1
    back = np.flatnonzero(~lay.closed & (np.hypot(*relative[last, 3].T) <= lay.eps))
    if len(back):  # an open curve back at its start
        parts.append((lay.start[back], np.zeros(len(back)), last[back], np.ones(len(back))))
    cat = joined([Starts(p[0], p[1], p[2], p[3], np.zeros(len(p[0]), dtype=bool)) for p in parts])
    c = lay.curve[cat.i]
    x, i, si, j, uj = merged(relative, cat.i, cat.s, cat.j, cat.u, lay.extent[c], c)
    c = lay.curve[i]
    offsets = np.searchsorted(c, np.arange(m + 1))
    return SetCrossings(x, c, lay.local(i), si, lay.local(j), uj, offsets, overlap)


def _run_together(relative: Array, lay: Layout, i: Index, s: Array, j: Index) -> Mask:
    """Whether branch ``(i, s)`` stays within the slack ``eps`` of segment ``j`` (or of its
    neighbours but ``i``) at ``s`` and a flattening tolerance of arc either side of it: two
    branches that trace one stretch twice do, two that graze (a hairpin whose strands pass
    within the tolerance, 3.4e-6 apart at a size of 6,000) part as the square of the arc.
    Called an overlap, such a graze came and went with the curve's extent."""
    from ...bezier import horner, speed
    from ...nearest import distances

    if not len(i):
        return np.zeros(0, dtype=bool)
    c = lay.curve[i]
    a = power(relative[i])
    step = lay.own_tol[i] / np.maximum(np.hypot(*speed(a, s).T), np.finfo(np.float64).tiny)
    first, last = lay.start[c], lay.start[c] + lay.k[c] - 1
    out = np.ones(len(i), dtype=bool)
    for shift in (-1.0, 1.0, 0.0):  # a graze parts at once: the rows left are asked on
        r = np.flatnonzero(out)
        p = horner(a[r], np.clip(s[r] + shift * step[r], 0.0, 1.0))
        near = np.full(len(r), np.inf)
        for h in (j[r] - 1, j[r], j[r] + 1):  # its neighbours too, round a closed seam
            shut = lay.closed[c[r]]
            h = np.where(h < first[r], np.where(shut, last[r], first[r]), h)
            h = np.where(h > last[r], np.where(shut, first[r], last[r]), h)
            d = distances(relative[h], p)[0]
            near = np.minimum(near, np.where(h == i[r], np.inf, d))  # not the branch's own
        out[r] = near <= lay.eps[c[r]]
    return out


class _Found(NamedTuple):
    crossings: SetCrossings
    used: Mask
    starts: Starts
    tree: tuple[Any, Any, Mask, Index, Array] | None


def _gated(sh: Shape, at: Array, lay: Layout, offsets: Index, cuts: Index | None) -> _Lines:
    """:func:`_lines` of the curves ``cuts[g]:cuts[g + 1]``, group after group (their
    flattenings exist a group at a time), or of all curves at once without ``cuts``."""
    if cuts is None or len(cuts) <= 2:
        return _lines(sh, at, lay, offsets)
    parts = []
    for lo, hi in zip(cuts[:-1].tolist(), cuts[1:].tolist(), strict=True):
        a, b = int(offsets[lo]), int(offsets[hi])
        sub = lay.curves(lo, hi)
        parts.append(_lines(sh.part(a, b), at[a:b], sub, offsets[lo : hi + 1] - a))
    return _Lines(np.concatenate([q.simple for q in parts]),
                  np.concatenate([q.turned for q in parts]))  # fmt: skip


def _search(
    segments: Array,
    offsets: Index,
    lay: Layout,
    shape: Shape | None,
    progress: Progress,
    cuts: Index | None = None,
) -> _Found:
    """The search over every curve of ``lay`` (:func:`.layout.localised`) at once (module
    notes); ``cuts`` groups the curves for the gate (:func:`_gated`)."""
    sh = as_shape(segments if shape is None else shape)
    origin = segments[lay.start, 0]
    at = origin[lay.curve]
    lines = _gated(sh, at, lay, offsets, cuts)
    relative = segments - at[:, None, :]  # translation changes nothing
    hard = ~lines.simple[lay.curve]  # segments of curves whose flattening crosses itself
    # a simple flattening: no pairs to look at, and no segment traced twice
    used = np.ones(len(segments), dtype=bool)
    found_starts = []
    index = None
    if hard.any():
        used[hard] = ~duplicates(relative[hard], lay.curve[hard])
        a = power(relative)
        counts = coarse_counts(relative, a, lay.own_tol, lay.curve)
        count = np.where(used & hard, counts, 0)
        shift = at if len(lay.start) > 1 else None  # each segment's curve's first point
        n = int(count.sum())
        batches: Iterator[tuple[Pairs, float]]
        if n <= _SLAB:  # one tree, kept for search_again
            g = pieces_of(relative, a, count, count > 0)
            eps = lay.eps[lay.curve[g.i]]
            boxes = _boxes(g, eps, None if shift is None else shift[g.i])
            tree = _tree(boxes)
            batches = _asked(tree, g, boxes, lay)
            index = (tree, g, np.zeros(len(segments), dtype=bool), counts, lay.own_tol)
        else:
            batches = _slabs(relative, a, count, shift, lay)

        def halved(batch: tuple[Pairs, float]) -> tuple[Starts, float]:
            return starts(a, relative, lay, batch[0]), batch[1]

        # the next batch of pairs is found while the last ones are halved
        for some, done in pipelined(batches, halved, worth=n > _ASK):
            found_starts.append(some)
            if progress is not None:
                progress(0.9 * done)
    st = joined(found_starts)
    found = _finish(relative, lay, lines, sh, used, st)
    if progress is not None:
        progress(1.0)
    point = found.point + origin[found.curve]
    return _Found(found._replace(point=point), used, st, index)


def _asked(tree: Any, g: Pieces, boxes: Any, lay: Layout) -> Iterator[tuple[Pairs, float]]:
    """The near pairs of the pieces ``g`` in ``tree``, each once, :func:`.pairs.ordered`,
    ``_ASK`` pieces asking at a time (bounded memory), with the fraction of them asked."""
    n = len(g.i)
    every, none = np.arange(n), np.zeros(n, dtype=bool)
    for first in range(0, n, _ASK):
        q, r = _query(tree, g, boxes, every[first : first + _ASK], g, none, lay)
        keep = q < r  # each pair asked from both ends
        yield ordered(g, q[keep], g, r[keep]), min(first + _ASK, n) / n


def _slabs(
    relative: Array, a: Array, count: Index, shift: Array | None, lay: Layout
) -> Iterator[tuple[Pairs, float]]:
    """The near pairs of the ``count`` pieces of each segment, found slab by slab, each
    once, :func:`.pairs.ordered`, with the fraction of the slabs done.

    Every piece's box lies in its segment's control-point box grown by twice the pieces'
    bound and the slack (a piece's chord has its ends on the segment, which stays in its
    control points' hull).  The segments are sorted by the left side ``x0`` of those boxes
    and cut into slabs of about ``_SLAB`` pieces.  A slab's tree holds its own pieces'
    boxes; its members are the segments whose boxes overlap the slab's span of ``x``
    (found among those sorted by ``x0`` within the widest box before it), which own all
    the pieces whose boxes can meet the slab's, and each member's pieces ask the tree,
    ``_QUERY`` boxes at a time.  The boxes are those one tree over all pieces would hold,
    so the pairs are its pairs, each kept once by the order of the pieces along the curve
    (as there); only a slab's members' pieces exist at a time, and the geometry of its
    own boxes (made once, for the tree and the queries) and of one query's others (the
    noisy circle of 1e6 points: 1.33 GB at most, 1.49 GB with every member's boxes made
    at once).
    """
    k = len(count)
    x = relative[:, :, 0]
    top = np.maximum(np.hypot(*(2.0 * a[:, 2]).T), np.hypot(*(2.0 * a[:, 2] + 6.0 * a[:, 3]).T))
    with np.errstate(invalid="ignore", divide="ignore"):
        bound = np.nan_to_num(2.0 * top / (8.0 * np.maximum(count, 1) ** 2), posinf=np.inf)
    eps = lay.eps[lay.curve]
    lo, hi = x.min(axis=1), x.max(axis=1)
    if shift is not None:
        lo, hi = lo + shift[:, 0], hi + shift[:, 0]
    pad = bound + eps + 1e-12 * (np.abs(lo) + np.abs(hi))
    lo, hi = lo - pad, hi + pad
    want = np.flatnonzero(count > 0)
    order = want[np.argsort(lo[want], kind="stable")]
    xs = lo[order]
    wide = float(np.max(hi[want] - lo[want])) * (1.0 + 1e-9)
    first_piece = np.cumsum(count) - count  # each piece's place along the curve
    along = np.cumsum(count[order])
    cuts = np.unique(np.searchsorted(along, np.arange(_SLAB, int(along[-1]), _SLAB), "right"))
    ends = np.unique(np.concatenate([[0], cuts[cuts < len(order)], [len(order)]]))
    for f, e in zip(ends[:-1].tolist(), ends[1:].tolist(), strict=True):
        m0 = int(np.searchsorted(xs, xs[f] - wide, "left"))
        m1 = int(np.searchsorted(xs, np.max(hi[order[f:e]]), "right"))
        near = order[m0:m1]
        member = np.zeros(k, dtype=bool)
        member[near[hi[near] >= xs[f]]] = True  # the segments across the slab's span of x
        sub = pieces_of(relative, a, count, member)
        asked = np.zeros(k, dtype=bool)
        asked[order[f:e]] = True
        ask = np.flatnonzero(asked[sub.i])
        lo_box, hi_box = _corners(sub, eps[sub.i], None if shift is None else shift[sub.i])
        # the tree holds the slab's own pieces; every member asks it, a block at a time
        own = _diagonals(lo_box[ask], hi_box[ask])  # the tree's, and the queries' where theirs
        tree = _tree(own)
        mine = np.full(len(sub.i), -1, dtype=np.intp)
        mine[ask] = np.arange(len(ask))
        starts_of = np.flatnonzero(np.concatenate([[True], sub.i[1:] != sub.i[:-1]]))
        rank = np.arange(len(sub.i)) - np.repeat(starts_of, count[sub.i[starts_of]])
        place = first_piece[sub.i] + rank
        none = np.zeros(len(sub.i), dtype=bool)
        for at in range(0, len(sub.i), _ASK):
            found = [(np.zeros(0, dtype=np.intp), np.zeros(0, dtype=np.intp))]
            for first in range(at, min(at + _ASK, len(sub.i)), _QUERY):
                chunk = slice(first, min(first + _QUERY, at + _ASK, len(sub.i)))
                r, q = tree.query(_boxes_at(own, mine[chunk], lo_box[chunk], hi_box[chunk]))
                r, q = r + first, ask[q]
                keep = place[q] < place[r]  # a pair of two of the slab's pieces is seen twice
                found.append(near_pairs(sub, q[keep], sub, r[keep], none, lay))
            q, r = np.concatenate([p[0] for p in found]), np.concatenate([p[1] for p in found])
            done = min(at + _ASK, len(sub.i)) / len(sub.i)
            yield ordered(sub, q, sub, r), (f + done * (e - f)) / len(order)
        del tree, own


def _boxes_at(own: Any, mine: Index, lo: Array, hi: Array) -> Any:
    """The box geometries of some pieces: ``own[mine]`` where ``mine >= 0`` (made for the
    tree already), new ones from the corners ``lo``, ``hi`` elsewhere."""
    out = np.empty(len(mine), dtype=object)
    have = mine >= 0
    out[have] = own[mine[have]]
    new = ~have
    if new.any():
        out[new] = _diagonals(lo[new], hi[new])
    return out


def search_set(
    segments: Array,
    offsets: Index,
    closed: Mask,
    tolerance: Array,
    extent: Array,
    shape: Shape | None = None,
    *,
    progress: Progress = None,
) -> SetCrossings:
    """The self-intersections of every curve of a set, in one search (module notes).

    ``segments`` ``(K, 4, 2)`` of all curves, curve ``c`` owning
    ``offsets[c]:offsets[c + 1]`` (at least one each); ``closed``, ``tolerance`` and
    ``extent`` ``(m,)`` are each curve's.  Curve by curve the answer is
    :func:`self_intersections` of that curve alone.

    >>> from spline import build
    >>> eight = build([[1, 1], [2, 0], [1, -1], [-1, 1], [-2, 0], [-1, -1]], closed=True)
    >>> ring = build([[5, 0], [6, 0], [6, 1]], closed=True)
    >>> seg = np.concatenate([eight.segments, ring.segments])
    >>> found = search_set(seg, np.array([0, 6, 9]), np.array([True, True]),
    ...                    np.array([4e-3, 1e-3]), np.array([4.0, 1.5]))
    >>> found.curve.tolist(), found.first.tolist(), found.offsets.tolist()
    ([0], [2], [0, 1, 1])
    """
    offsets = np.asarray(offsets, dtype=np.intp)
    closed, tolerance = np.asarray(closed, dtype=bool), np.asarray(tolerance, dtype=np.float64)
    extent = np.asarray(extent, dtype=np.float64)
    sh = as_shape(segments if shape is None else shape)
    count = np.diff(offsets)
    # the gate's groups: by the flattening's vertices at each segment's own tolerance
    whole = localised(layout(offsets, closed, tolerance, extent, NEAR), segments)
    own = whole.own_tol
    vertices = np.add.reduceat(piece_counts(sh.x, sh.y, own), offsets[:-1]) + 1.0
    group = ((np.cumsum(vertices) - vertices) // _VERTICES).astype(np.intp)
    cuts = np.concatenate([[0], np.flatnonzero(np.diff(group)) + 1, [len(count)]])
    # the pairs' batches: whole groups, about _SEGMENTS segments each
    size = offsets[cuts[1:]] - offsets[cuts[:-1]]
    batch = ((np.cumsum(size) - size) // _SEGMENTS).astype(np.intp)
    edges = np.concatenate([[0], np.flatnonzero(np.diff(batch)) + 1, [len(size)]])
    parts: list[SetCrossings] = []
    for g0, g1 in zip(edges[:-1].tolist(), edges[1:].tolist(), strict=True):
        lo, hi = int(cuts[g0]), int(cuts[g1])
        a, b = int(offsets[lo]), int(offsets[hi])
        tick = None
        if progress is not None:

            def tick(f: float, done: float = float(a), share: float = float(b - a)) -> None:
                progress((done + f * share) / max(len(segments), 1))

        part = _search(segments[a:b], offsets[lo : hi + 1] - a, whole.curves(lo, hi),
                       sh.part(a, b), tick, cuts[g0 : g1 + 1] - lo)  # fmt: skip
        parts.append(part.crossings._replace(curve=part.crossings.curve + lo))
    return _joined_sets(parts, len(count))


def _joined_sets(parts: list[SetCrossings], m: int) -> SetCrossings:
    """The crossings of consecutive groups of curves, as one set of ``m`` curves."""

    def cat(n: int) -> Any:
        return np.concatenate([p[n] for p in parts])

    counts = np.bincount(cat(1), minlength=m)
    offsets = np.zeros(m + 1, dtype=np.intp)
    np.cumsum(counts, out=offsets[1:])
    point = cat(0).reshape(-1, 2)
    return SetCrossings(point, cat(1).astype(np.intp), cat(2).astype(np.intp), cat(3),
                        cat(4).astype(np.intp), cat(5), offsets, cat(7).astype(bool))  # fmt: skip


def search(
    segments: Array,
    closed: bool,
    tolerance: float,
    extent: float,
    shape: Shape | None = None,
    *,
    progress: Progress = None,
) -> Search:
    """:func:`self_intersections`, with what :func:`search_again` needs to check again."""
    lay = localised(one(len(segments), closed, tolerance, extent, NEAR), segments)
    found = _search(segments, np.array([0, len(segments)]), lay, shape, progress)
    return Search(found.crossings.one(0), segments, closed, tolerance, extent, found.used,
                  found.starts, found.tree)  # fmt: skip


def search_again(
    previous: Search, segments: Array, tolerance: float, extent: float, shape: Shape | None = None
) -> Search:
    """The :func:`search` of ``segments``, reusing ``previous`` where segments did not change.

    Starts of pairs of unchanged segments are kept; pairs with a changed
    segment, or one whose coarse pieces changed (with ``tolerance``, or with
    the crowd about it: :func:`.pieces.coarse_counts`), are searched again;
    Newton's method and the rest run on everything.  At the same
    ``tolerance`` and ``extent`` the result is the whole search's (the starts
    of two segments depend on those two, their pieces, ``tolerance`` and
    ``extent`` only); when they changed, the kept starts are those of the former ones,
    which differs from a whole search only where a crossing of two unchanged
    segments comes and goes with the tolerance (a touch within it).  Another
    first point or number of segments searches everything again.
    """
    if previous.segments.shape != segments.shape or not np.array_equal(
        previous.segments[0, 0], segments[0, 0]
    ):
        return search(segments, previous.closed, tolerance, extent, shape)
    closed = previous.closed
    if previous.tree is None:  # the former curve was simple: nothing to reuse
        return search(segments, closed, tolerance, extent, shape)
    sh = as_shape(segments if shape is None else shape)
    origin = segments[0, 0]
    relative = segments - origin
    lay = localised(one(len(segments), closed, tolerance, extent, NEAR), segments)
    offsets = np.array([0, len(segments)])
    used = ~duplicates(relative)
    lines = _lines(sh, origin[None, :], lay, offsets)
    if lines.simple[0]:  # as in search: no pairs to look at
        st = joined([])
        found = _finish(relative, lay, lines, sh, used, st).one(0)
        crossings = found._replace(point=found.point + origin)
        return Search(crossings, segments, closed, tolerance, extent, used, st, None)
    dirty = (segments != previous.segments).any(axis=(1, 2)) | (used != previous.used)
    a = power(relative)
    tree, g, stale, was, own = previous.tree
    # a segment's pieces change with the tolerance and with the crowd about it, and its
    # pairs' judgements with its own tolerance beside a short segment (a neighbour's
    # chord: layout.localised); a tolerance that changed alone is as the docstring says
    counts = coarse_counts(relative, a, lay.own_tol)
    local = (lay.own_tol < tolerance) | (own < previous.tolerance)
    dirty |= (counts != was) | (local & (lay.own_tol != own))
    stale = stale | dirty  # segments whose pieces in the tree are out of date
    if np.count_nonzero(stale) > len(stale) // 4:
        return search(segments, closed, tolerance, extent, shape)
    eps = NEAR * extent
    h = pieces_of(relative, a, counts, stale & used)
    ask = np.flatnonzero(dirty[h.i])
    boxes = _boxes(h, np.full(len(h.i), 3.0 * eps))  # the tree's grew by the former extent's
    q, r = _query(tree, g, boxes, ask, h, stale[g.i], lay)
    q2, r2 = _query(_tree(boxes), h, boxes, ask, h, np.zeros(len(h.i), dtype=bool), lay)
    keep = (q2 < r2) | ~dirty[h.i[r2]]  # a pair of two changed segments asked once
    pairs = [ordered(h, q, g, r), ordered(h, q2[keep], h, r2[keep])]
    old = previous.starts
    clean = ~dirty[old.i] & ~dirty[old.j]
    kept = Starts(old.i[clean], old.s[clean], old.j[clean], old.u[clean], old.parallel[clean])
    st = joined([kept, *(starts(a, relative, lay, p) for p in pairs)])
    found = _finish(relative, lay, lines, sh, used, st).one(0)
    crossings = found._replace(point=found.point + origin)
    index = (tree, g, stale, counts, lay.own_tol)
    return Search(crossings, segments, closed, tolerance, extent, used, st, index)


def self_intersections(
    segments: Array,
    closed: bool,
    tolerance: float,
    extent: float,
    shape: Shape | None = None,
    *,
    progress: Progress = None,
) -> Crossings:
    """Self-intersections of the curve, found on pieces and refined (module notes).

    ``tolerance`` is the flattening's, ``extent`` the curve's size ``E``;
    ``shape`` the segments' :class:`~spline.analysis.shape.Shape` if already known;
    ``progress``, if given, receives the fraction done (0 to 1) a few times.

    >>> from spline import build
    >>> eight = build([[1, 1], [2, 0], [1, -1], [-1, 1], [-2, 0], [-1, -1]], closed=True)
    >>> found = self_intersections(eight.segments, True, 1e-3, 4.0)
    >>> (found.point.round(12) + 0.0).tolist(), found.first.tolist(), found.s.round(12).tolist()
    ([[0.0, 0.0]], [2], [0.5])
    """
    return search(segments, closed, tolerance, extent, shape, progress=progress).crossings


def region_covers(outline: Array, polygon: Array, slack: float) -> bool:
    """Whether the region inside the closed polyline ``outline``, grown by ``slack``,
    covers the closed polygon through ``polygon`` ``(n, 2)``.

    >>> square = np.array([[0, 0], [2, 0], [2, 2], [0, 2], [0, 0]], dtype=float)
    >>> region_covers(square, np.array([[0, 0], [2, 0], [1, 1]]), 1e-9)
    True
    >>> region_covers(square, np.array([[0, 0], [2, 0], [1, 3]]), 1e-9)
    False
    """
    return bool(regions_cover([outline], [polygon], np.array([slack]))[0])


def regions_cover(outlines: list[Array], polygons: list[Array], slack: Array) -> Mask:
    """:func:`region_covers` of each outline, polygon and slack, in one GEOS call each."""
    import shapely

    out: Mask = np.zeros(len(outlines), dtype=bool)
    if not outlines:
        return out

    def made(rings: list[Array], make: Any) -> Any:
        coords = np.concatenate(rings)
        return make(coords, indices=np.repeat(np.arange(len(rings)), [len(r) for r in rings]))

    regions = shapely.polygons(made(outlines, shapely.linearrings))
    grown = shapely.buffer(regions, np.asarray(slack, dtype=np.float64), quad_segs=2)
    lines = made([np.concatenate([p, p[:1]]) for p in polygons], shapely.linestrings)
    out[:] = shapely.covers(grown, lines)
    return out


def polygon_simple(points: Array, closed: bool) -> bool:
    """Whether the polygon (``closed``) or polyline through ``points`` ``(n, 2)`` is simple.

    Consecutive repeats are dropped first.  A closed polygon may touch itself
    only at its closing vertex; an open polyline whose end returns to its start
    is not simple (as in :func:`self_intersections`).

    >>> square = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], dtype=float)
    >>> polygon_simple(square, True), polygon_simple(square[[0, 2, 1, 3]], True)
    (True, False)
    """
    return bool(polygons_simple([points], [closed])[0])


def polygons_simple(points: Sequence[Array], closed: Sequence[bool]) -> Mask:
    """:func:`polygon_simple` of each polygon or polyline, in one GEOS call.

    >>> square = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], dtype=float)
    >>> polygons_simple([square, square[[0, 2, 1, 3]], square[:2]], [True, True, False]).tolist()
    [True, False, True]
    """
    import shapely

    out: Mask = np.zeros(len(points), dtype=bool)
    rings, asked = [], []
    for k, (p, shut) in enumerate(zip(points, closed, strict=True)):
        ring = np.concatenate([p, p[:1]]) if shut else p
        fresh = np.ones(len(ring), dtype=bool)
        fresh[1:] = np.any(ring[1:] != ring[:-1], axis=1)
        ring = ring[fresh]
        if len(ring) < (4 if shut else 2) or (not shut and np.all(ring[0] == ring[-1])):
            continue
        rings.append(ring)
        asked.append(k)
    if rings:
        owner = np.repeat(np.arange(len(rings)), [len(r) for r in rings])
        lines = shapely.linestrings(np.concatenate(rings), indices=owner)
        out[asked] = shapely.is_simple(lines)
    return out


def crossing_edges(points: Array, closed: bool) -> NDArray[np.intp]:
    """The edges of the polygon (``closed``) or polyline through ``points`` that cross another.

    Edge ``j`` runs from point ``j`` to the next; neighbouring edges meet at
    their shared point only, unless one folds back over the other.

    >>> bowtie = np.array([[0, 0], [1, 1], [1, 0], [0, 1]], dtype=float)
    >>> crossing_edges(bowtie, True).tolist()
    [0, 2]
    """
    import shapely

    ring = np.concatenate([points, points[:1]]) if closed else points
    edges = shapely.linestrings(np.stack([ring[:-1], ring[1:]], axis=1))
    a, b = shapely.STRtree(edges).query(edges, predicate="intersects")
    m = len(edges)
    gap = np.abs(a - b)
    apart = (gap > 1) & ~(closed & (gap == m - 1))
    near = (gap == 1) | (closed & (gap == m - 1))
    if near.any():  # neighbours meet at their shared point only, unless they fold back
        meet = shapely.intersection(edges[a[near]], edges[b[near]])
        folded = shapely.get_type_id(meet) != 0  # not a point
        apart[np.flatnonzero(near)[folded]] = True
    out: NDArray[np.intp] = np.unique(np.concatenate([a[apart], b[apart]])).astype(np.intp)
    return out
