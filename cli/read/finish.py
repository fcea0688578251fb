"""The readers' curves made :class:`~cli.read.model.InputCurve`: names, closing, point counts.

Rules in :mod:`cli.read`.
"""

from __future__ import annotations

from collections import Counter
from pathlib import PurePath

import numpy as np

from ..names import Unique, clean_name, quote
from . import model
from .model import (
    EXTERIOR,
    INTERIOR,
    Array,
    Curves,
    Feature,
    InputCurve,
    InputError,
    Raw,
    ReadOptions,
    Unit,
)


def _stem(source: str) -> str:
    if source == "<stdin>":
        return "stdin"
    return PurePath(source).stem or "curve"


def finish(
    source: str, raws: list[Raw], options: ReadOptions, features: list[Feature] | None = None
) -> Curves:
    """Names, closing and point counts: the readers' curves made :class:`InputCurve`.

    In a collection (an input of several curves; a polygon and its holes
    count as one), a curve with too few distinct points, or a null or empty
    geometry, is left out, with the holes of a polygon left out: its error
    goes to ``Curves.left_out`` and the rest is read.  Alone, or with
    ``strict``, it fails the input.  Rings of one unit share a
    :class:`~cli.read.model.Unit`; a CSV or JSON shape's roles come from how
    its rings nest (:func:`spline.nesting.nesting`).
    """
    total = sum(len(r.points) for r in raws)
    limit = model.MAX_POINTS  # read now: tests lower it
    if total > limit:
        raise InputError(source, None, f"{total} points, more than the limit of {limit}")
    stem = clean_name(_stem(source))
    unnamed = sum(r.name is None and r.hole is None for r in raws)
    unique = Unique()
    names: list[str] = []
    by_raw: list[InputCurve | None] = [None] * len(raws)
    left_out: list[InputError] = []
    # units: a curve, or a polygon with its holes (a hole goes with its outer ring)
    several = sum(r.hole is None for r in raws) > 1 and not options.strict
    gone: set[int] = set()  # the outer rings left out
    holes = Counter(r.hole[0] for r in raws if r.hole is not None)  # of each outer ring
    first: InputError | None = None
    k = 0
    counts = _counted(raws, options.closed)
    for j, raw in enumerate(raws):
        if raw.hole is not None:
            base = f"{names[raw.hole[0]]}-hole-{raw.hole[1]}"
        elif raw.name is None:
            k += 1
            base = stem if unnamed == 1 else f"{stem}-{k}"
        else:
            base = clean_name(raw.name)
        names.append(unique(base))
        if raw.hole is not None and raw.hole[0] in gone:
            continue  # its polygon is left out, and said so
        try:
            if raw.absent is not None:  # named, as every curve's problem is
                problem = InputError(source, raw.where, f"curve {quote(names[-1])}: {raw.absent}")
                problem.absent = True
                raise problem
            by_raw[j] = _curve(source, raw, names[-1], counts[j])
        except InputError as exc:
            if not several:
                raise
            exc.with_traceback(None)  # kept: without its frames, which would hold it in a cycle
            if holes[j]:  # its holes go with it: said
                absent, said = exc.absent, "1 hole" if holes[j] == 1 else f"{holes[j]} holes"
                exc = InputError(exc.source, exc.place, f"{exc.message} (its {said} with it)")
                exc.absent = absent
            first = first or exc
            left_out.append(exc)
            gone.add(j)
    _units(raws, by_raw, names)
    curves = [c for c in by_raw if c is not None]
    if not curves:  # nothing of the collection can be built: its first problem
        assert first is not None
        raise first
    return Curves(curves, left_out, features, by_raw)


def _units(raws: list[Raw], by_raw: list[InputCurve | None], names: list[str]) -> None:
    """Give the rings of each unit their :class:`Unit`, and a shape's rings their roles;
    ``names`` are every curve's, left-out ones too (a left-out curve keeps its name)."""
    units: dict[tuple[str, object], list[int]] = {}
    for j, raw in enumerate(raws):
        key = ("unit", raw.unit) if raw.unit is not None else ("shape", raw.shape)
        # a shape's rings nest among all of them, left-out ones too (a hole of a
        # left-out outline goes with it); a GeoJSON unit says its roles itself
        if key[1] is not None and (by_raw[j] is not None or key[0] == "shape"):
            units.setdefault(key, []).append(j)
    distinct = Unique()  # two features of one name are two shapes: X and X-2, as their rings
    curve_names = set(names)
    for (how, _), members in units.items():
        if how == "shape":
            _shape_roles(raws, members, by_raw)
        else:
            for j in members:
                c = by_raw[j]
                if c is not None:
                    c.role, c.part = raws[j].role, raws[j].part
        rings = [c for c in (by_raw[j] for j in members) if c is not None]
        if not rings:
            continue
        head = raws[members[0]]
        name = head.unit_name if how == "unit" else head.shape
        # a GeoJSON unit is what it says, whatever is left out; a shape is one polygon
        # when its rings left make one
        one = len({c.part for c in rings}) == 1
        kind = head.unit_kind or ("Polygon" if one else "MultiPolygon")
        base = clean_name(name) if name else rings[0].name
        if base in curve_names and base not in {c.name for c in rings}:
            base = rings[0].name  # a curve outside it has the name: its outline's, renamed
        unit = Unit(distinct(base), kind)
        for c in rings:
            c.unit = unit


def _shape_roles(raws: list[Raw], members: list[int], by_raw: list[InputCurve | None]) -> None:
    """Roles of a CSV or JSON shape's rings by how they nest (:func:`spline.nesting.nesting`,
    on every ring as read); a hole whose outline is left out is left out with it."""
    from spline.nesting import nesting

    shown = [j for j in members if len(raws[j].points)]
    depth, parent = nesting([raws[j].points for j in shown])
    part = np.cumsum(depth % 2 == 0) - 1  # the exteriors, numbered in order
    for k, j in enumerate(shown):
        c = by_raw[j]
        if c is None:
            continue
        if depth[k] % 2 == 0:
            c.role, c.part = EXTERIOR, int(part[k])
        elif by_raw[shown[parent[k]]] is None:  # its outline is left out, and said so
            by_raw[j] = None
        else:
            c.role, c.part = INTERIOR, int(part[parent[k]])


def _counted(raws: list[Raw], forced: bool | None) -> list[tuple[bool, bool, int]]:
    """Per curve: whether it is closed, whether it ends where it starts, and its distinct
    points as :func:`spline.build` keeps them (repeats dropped, wrap-around included);
    for a closed curve of at most two distinct points, wherever they repeat, that many.

    All curves at once: points side by side, sums over offsets.
    """
    if not raws:
        return []
    n = np.array([len(r.points) for r in raws], dtype=np.int64)
    p = np.concatenate([r.points for r in raws]) if n.sum() else np.zeros((0, 2))
    o = np.concatenate([[0], np.cumsum(n)])
    first, last = o[:-1], np.maximum(o[1:] - 1, 0)
    loops = n >= 2
    if len(p):
        loops &= (p[last] == p[np.minimum(first, len(p) - 1)]).all(axis=1)
    said = [forced if forced is not None else r.closed for r in raws]
    closed = np.array([x if x is not None else bool(lo) for x, lo in zip(said, loops, strict=True)])
    kept = n - (closed & loops)  # a closed curve loses its closing duplicate
    start = np.repeat(first, n)  # each point's curve's first point
    step = np.ones(len(p), dtype=bool)  # differs from the point before it in its curve
    step[1:] = (p[1:] != p[:-1]).any(axis=1)
    step[first[n > 0]] = False
    other = (p != p[start]).any(axis=1)  # differs from its curve's first point
    live = np.arange(len(p)) < np.repeat(first + kept, n)  # not a dropped closing duplicate
    closed_at = np.repeat(closed, n)
    counted = step & live & (other | ~closed_at)
    total = np.concatenate([[0], np.cumsum(counted)])
    k = np.where(kept > 0, 1 + total[o[1:]] - total[first], 0)
    # a ring needs three distinct points, not three changes: A B A B has two (a GIS
    # reader refuses it as a ring of no area); two points, the first and the first
    # other, and is any point neither?
    apart = np.flatnonzero(other & live)
    at = np.searchsorted(apart, first)
    second = apart[np.minimum(at, len(apart) - 1)] if len(apart) else first
    has = (at < len(apart)) & (second < o[1:])
    third = other & live & (p != p[np.repeat(np.where(has, second, first), n)]).any(axis=1)
    thirds = np.concatenate([[0], np.cumsum(third)])
    few = closed & (kept > 0) & (thirds[o[1:]] == thirds[first])  # at most two distinct
    k = np.where(few, np.minimum(k, 1 + has), k)
    return list(zip(closed.tolist(), loops.tolist(), k.tolist(), strict=True))


def _drop_last(a: Array | None) -> Array | None:
    return None if a is None else a[:-1]


def _curve(source: str, raw: Raw, name: str, counted: tuple[bool, bool, int]) -> InputCurve:
    p, m, t, b = raw.points, raw.tangents, raw.tension, raw.bias
    closed, loops, k = counted
    if closed and loops:
        p, m, t, b = p[:-1], _drop_last(m), _drop_last(t), _drop_last(b)
    need = 3 if closed else 2
    if k < need:
        kind = "a closed" if closed else "an open"
        plural = "" if k == 1 else "s"
        raise InputError(
            source,
            raw.where,
            f"curve {quote(name)} has {k} distinct point{plural}; "
            f"{kind} curve needs at least {need}",
        )
    place = raw.where if raw.where.startswith("$") else f"line {raw.where}"
    return InputCurve(name, p, closed, m, t, b, source, place)
