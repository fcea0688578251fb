"""``check`` on a set: crossings between the curves of one input, and its polygons.

Decisions:

* ``intersections``: every pair of curves of one input that cross or touch
  (:func:`spline.report.between`), named, with the points; pairs of inputs
  are not compared (each input is its own set).
* ``polygons``: one record per shape (:class:`~cli.read.model.Unit`: a
  GeoJSON Polygon or MultiPolygon, a CSV or JSON shape) with its rings.  A
  polygon is ``simple`` when each ring is simple, no two of its rings cross
  or touch, and GEOS calls the polygon of the rings' flattenings valid (no
  hole outside its outline, no nested holes, no outline inside another
  part's: :func:`spline.report.polygon_problems`, whose reason is
  ``problem``); its ``intersections`` are those of its rings with each other
  and with themselves.  A polygon of one ring, its outline, is that ring:
  when the ring is simple GEOS is not asked (a flattening that comes within
  the tolerance of itself is no invalid polygon then).
* ``--require disjoint`` fails for each pair of curves of one input that
  cross or touch; ``--require simple`` fails for each polygon that is not
  simple, as for each curve.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from ..names import quote
from ..pipeline import Built, shown
from ..read.model import EXTERIOR
from .render import union, units_of
from .report_text import decimals_for, points_text


@dataclass(frozen=True)
class Pair:
    """Two curves of one input that cross or touch, and where."""

    source: str
    curves: tuple[str, str]
    points: list[tuple[float, float]]
    decimals: int = 6
    """Of the points in the text report: within 1e-7 of the two curves' joint box."""


@dataclass(frozen=True)
class Polygon:
    """A shape's rings and whether they make a valid polygon."""

    source: str
    name: str
    kind: str
    rings: list[tuple[str, str]]  # (name, role)
    simple: bool
    points: list[tuple[float, float]]
    problem: str | None = None
    """Why GEOS calls the smoothed polygon invalid (None: valid)."""
    decimals: int = 6
    """Of the points in the text report: within 1e-7 of the rings' joint box."""


def set_reports(
    good: Sequence[tuple[str, list[Built]]], simple: dict[int, tuple[bool, list[Any]]]
) -> tuple[list[Pair], list[Polygon]]:
    """The pairs and polygons of every input; ``simple`` is each curve's own (by id of its
    Built): whether it is simple, and its self-intersections."""
    from spline.report import between, polygon_problems

    from ..names import shown_text

    pairs: list[Pair] = []
    polygons: list[Polygon] = []
    for source, built in good:
        named = shown_text(shown(source))
        found = between([b.curve for b in built])
        within: dict[int, list[tuple[float, float]]] = {}
        crossed: set[int] = set()
        for f in found:
            a, b = built[f.first], built[f.second]
            points = [(x, y) for x, y in f.points.tolist()]
            pairs.append(
                Pair(named, (a.name, b.name), points, decimals_for(union([a.bbox, b.bbox])))
            )
            if a.source.unit is not None and a.source.unit is b.source.unit:
                within.setdefault(id(a.source.unit), []).extend(points)
                crossed.add(id(a.source.unit))
        units = [rings for rings in units_of(built) if rings[0].source.unit is not None]
        shut = [rings for rings in units if all(r.closed for r in rings)]
        closed = [rings for rings in shut if not _one_simple_ring(rings, simple)]
        problems = polygon_problems(
            [[r.curve for r in rings] for rings in closed],
            [[r.source.part for r in rings] for rings in closed],
            [[r.source.role == EXTERIOR for r in rings] for rings in closed],
        )  # all of the input's polygons at once
        problem_of = {
            id(rings[0].source.unit): p for rings, p in zip(closed, problems, strict=True)
        }
        for rings in units:
            unit = rings[0].source.unit
            assert unit is not None
            own = [simple.get(id(r), (True, [])) for r in rings]
            points = list(within.get(id(unit), [])) + [p for _, ps in own for p in ps]
            problem = problem_of.get(id(unit))
            ok = id(unit) not in crossed and all(s for s, _ in own) and problem is None
            roles = [(r.name, r.source.role or "") for r in rings]
            polygons.append(Polygon(named, unit.name, unit.kind, roles, ok, points, problem,
                                    decimals_for(union([r.bbox for r in rings]))))  # fmt: skip
    return pairs, polygons


def _one_simple_ring(rings: list[Built], simple: dict[int, tuple[bool, list[Any]]]) -> bool:
    """A polygon of one ring, its outline, that is simple: that ring is the polygon, and GEOS
    is not asked (it is asked of a single ring that is not simple, for its reason)."""
    if len(rings) != 1 or rings[0].source.role != EXTERIOR:
        return False
    own = simple.get(id(rings[0]))
    return own is not None and own[0]


def set_json(pairs: list[Pair], polygons: list[Polygon]) -> str:
    """``"intersections": [...], "polygons": [...]``: the document's members after ``curves``."""
    import json

    crossings = [
        {"curves": list(p.curves), "source": p.source, "points": [list(x) for x in p.points]}
        for p in pairs
    ]
    shapes = [
        {
            "name": p.name,
            "source": p.source,
            "type": p.kind,
            "rings": [{"name": n, "role": r} for n, r in p.rings],
            "simple": p.simple,
            "problem": p.problem,
            "intersections": [list(x) for x in p.points],
        }
        for p in polygons
    ]
    return (
        '"intersections": ['
        + ",\n".join(json.dumps(c, allow_nan=False) for c in crossings)
        + '],\n"polygons": ['
        + ",\n".join(json.dumps(s, allow_nan=False) for s in shapes)
        + "]"
    )


def set_text(pairs: list[Pair], polygons: list[Polygon], sources: list[str]) -> str:
    """The text sections: polygons, then crossings between curves (one section per input
    of several curves)."""
    lines = []
    for p in polygons:
        roles = [r for _, r in p.rings]
        inner = roles.count("interior")
        lines += [
            f"polygon {quote(p.name)} ({p.source}): {len(roles)} "
            f"ring{'' if len(roles) == 1 else 's'}, {inner} hole{'' if inner == 1 else 's'}",
            f"  simple              {'yes' if p.simple else 'no'}"
            + (f" ({p.problem.lower()})" if p.problem else ""),
            f"  crossings           {points_text(p.points, len(p.points), p.decimals)}",
        ]
    for source in sources:
        here = [p for p in pairs if p.source == source]
        lines.append(f"between curves ({source}): "
                     + (f"{len(here)} pair{'' if len(here) == 1 else 's'} cross or touch"
                        if here else "none cross or touch"))  # fmt: skip
        lines += [f"  {quote(p.curves[0])} and {quote(p.curves[1])}: "
                  + points_text(p.points, len(p.points), p.decimals) for p in here]  # fmt: skip
    return "".join(line + "\n" for line in lines)


def failed_sets(pairs: list[Pair], polygons: list[Polygon], require: tuple[str, ...]) -> list[str]:
    """``--require disjoint`` and ``--require simple`` on pairs and polygons: a message each."""
    out = []
    if "simple" in require:
        out += [
            f"{p.source}: polygon {quote(p.name)} is not simple"
            + (f" ({p.problem.lower()})" if p.problem else "")
            for p in polygons
            if not p.simple
        ]
    if "disjoint" in require:
        out += [
            f"{p.source}: curves {quote(p.curves[0])} and {quote(p.curves[1])} cross or touch"
            for p in pairs
        ]
    return out
