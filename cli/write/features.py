"""What ``sample --format geojson|wkt`` writes: features whose geometries hold built curves.

Decisions:

* A GeoJSON input keeps its structure.  Every feature comes out in input
  order with its members unchanged (``id``, ``properties``, foreign members;
  not ``bbox``, which smoothing changes) and its geometry's types (and their
  foreign members, in GeoJSON; WKT has no place for them): a
  LineString stays a LineString even when it closes, a Polygon keeps its
  holes, a MultiPolygon stays one, a GeometryCollection keeps its members.
* A null geometry is passed through as null, and a Point or MultiPoint as it
  came, its positions' x and y (the warning says it has no curve).  A curve
  that was left out takes only itself away: a polygon whose exterior ring is
  left out goes with its holes, a feature with nothing left is left out, and
  the warning named each.  An empty geometry stays empty.
* The collection keeps the input collection's own members (``name``,
  ``crs``, foreign members; not ``bbox``) when every input has the same
  (:func:`collection_members`).
* Other inputs: a shape (:class:`~cli.read.model.Unit`) is a Polygon (one
  exterior ring) or a MultiPolygon, a closed curve a Polygon, an open one a
  LineString; each is a Feature with ``properties`` ``{"name": ...}``.
* Rings follow RFC 7946 (section 3.1.6): exterior rings counterclockwise,
  holes clockwise, in the input's y-up coordinates.  A ring whose curve runs
  the other way (the sign of its exact area, :func:`spline.region.signed_area`)
  is written backwards, its columns too.  A LineString keeps its direction.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from ..read.model import EXTERIOR, POINTS, Geometry
from .render import unit_name, units_of

if TYPE_CHECKING:
    from ..pipeline import Built, Input


@dataclass(eq=False)
class Ring:
    """A polygon's ring: its curve, and whether it is written backwards (RFC 7946)."""

    curve: Built
    backwards: bool


@dataclass(eq=False)
class Node:
    """A geometry to write; ``parts`` as :class:`cli.read.model.Geometry`'s, with a
    :class:`Built` for each line, a :class:`Ring` for each ring, a Node for each member
    of a GeometryCollection."""

    kind: str
    parts: Any
    members: dict[str, Any] | None = None  # the geometry's foreign members, as read


@dataclass(eq=False)
class Out:
    """A feature to write: the input's members (None: ``properties`` ``{"name": name}``),
    its name, and its geometry (None: null)."""

    members: dict[str, Any] | None
    name: str
    geometry: Node | None


def _ring(item: Built, exterior: bool) -> Ring:
    from spline.region import signed_area

    area = signed_area(item.curve.segments)
    return Ring(item, area < 0.0 if exterior else area > 0.0)


def _polygon(rings: list[Built | None]) -> list[Ring] | None:
    """A polygon's rings, exterior first; None when its exterior is left out."""
    if not rings or rings[0] is None:
        return None
    return [_ring(r, k == 0) for k, r in enumerate(rings) if r is not None]


def _node(g: Geometry, curve: Any) -> Node | None:
    """The geometry to write of ``g``, with its foreign members; ``curve(raw index)`` is its
    built curve or None."""
    node = _shape(g, curve)
    if node is not None:
        node.members = g.members
    return node


def _shape(g: Geometry, curve: Any) -> Node | None:
    kind, parts = g.kind, g.parts
    if kind in POINTS:
        return Node(kind, parts)  # as it came: its positions' x and y
    if kind == "GeometryCollection":
        members = [_node(m, curve) for m in parts]
        kept = [m for m in members if m is not None]
        return Node(kind, kept) if kept or not parts else None
    if kind == "LineString" and isinstance(parts, int):
        item = curve(parts)
        return None if item is None else Node(kind, item)
    if not parts:
        return Node(kind, [])  # empty, as it came
    if kind == "MultiLineString":
        lines = [x for x in map(curve, parts) if x is not None]
        return Node(kind, lines) if lines else None
    if kind == "Polygon":
        rings = _polygon([curve(j) for j in parts])
        return None if rings is None else Node(kind, rings)
    polygons = [_polygon([curve(j) for j in p]) for p in parts]
    kept_polygons = [p for p in polygons if p is not None]
    return Node(kind, kept_polygons) if kept_polygons else None


def _unit(rings: list[Built]) -> Node:
    """A shape (or a curve alone) of an input that is not GeoJSON."""
    head = rings[0]
    if head.source.unit is None:
        if head.curve.closed:
            return Node("Polygon", [_ring(head, True)])
        return Node("LineString", head)
    polygons: dict[int, list[Ring]] = {}
    for item in sorted(rings, key=lambda r: r.source.role != EXTERIOR):  # exteriors first
        polygons.setdefault(item.source.part, []).append(_ring(item, item.source.role == EXTERIOR))
    parts = [polygons[k] for k in sorted(polygons)]
    if head.source.unit.kind == "Polygon" and len(parts) == 1:
        return Node("Polygon", parts[0])
    return Node("MultiPolygon", parts)


def features_of(inputs: list[Input], members: bool = True) -> list[Out]:
    """The features of every input, in input order (module notes); ``members``: their
    members are to be written, so each must be one JSON can hold."""
    out: list[Out] = []
    for built in inputs:
        if built.features is None:
            out += [Out(None, unit_name(u), _unit(u)) for u in units_of(built)]
            continue
        of_source = {id(b.source): b for b in built}

        def curve(j: int, by_raw: Any = built.by_raw, of: Any = of_source) -> Built | None:
            source = by_raw[j]
            return None if source is None else of.get(id(source))

        if members:
            _writable(built.features, built)
        for f in built.features:
            if f.geometry is None:
                out.append(Out(f.members, "", None))
                continue
            node = _node(f.geometry, curve)
            if node is not None:
                items = curves_in(node)
                out.append(Out(f.members, items[0].name if items else "", node))
    return out


def _writable(features: list[Any], built: Input) -> None:
    """Refuse, before anything is written, a feature whose members JSON cannot hold (a NaN,
    an Infinity, a number beyond the doubles such as 1e999): they were read, not checked.

    All features in one ``json.dumps``; one by one only to find the first bad one.
    """
    members = [f.members for f in features if f.members is not None]
    members += [m for f in features for m, _ in _geometry_members(f.geometry, _place(f))]
    if not _unwritable(members):
        return
    for f in features:
        if f.members is not None and _unwritable(f.members):
            _refuse(built, _bad_place(f.members, f.where))
        for m, where in _geometry_members(f.geometry, _place(f)):
            if _unwritable(m):
                _refuse(built, _bad_place(m, where))


def _place(f: Any) -> str:
    """The place of a feature's geometry (a bare geometry's is its own)."""
    return str(f.where) if f.members is None else f"{f.where}.geometry"


def _geometry_members(g: Geometry | None, at: str) -> list[tuple[dict[str, Any], str]]:
    """The foreign members of the geometry ``g`` at ``at`` and of its members, with their
    places."""
    if g is None:
        return []
    out = [(g.members, at)] if g.members else []
    if g.kind == "GeometryCollection":
        for i, m in enumerate(g.parts):
            out += _geometry_members(m, f"{at}.geometries[{i}]")
    return out


def _bad_place(value: Any, where: str) -> str:
    """The JSON path, from ``where``, of the first member of ``value`` that JSON cannot hold."""
    if isinstance(value, dict):
        for key, member in value.items():
            at = f"{where}.{key}" if key.isidentifier() else f"{where}[{json.dumps(key)}]"
            if _unwritable(member):
                return _bad_place(member, at)
    elif isinstance(value, list):
        for i, member in enumerate(value):
            if _unwritable(member):
                return _bad_place(member, f"{where}[{i}]")
    return where  # the member itself: NaN, an Infinity, 1e999


def _refuse(built: Input, where: str) -> None:
    from ..read.model import InputError

    source = built[0].source.source if built else "<input>"
    raise InputError(source, where, "a member that is not a finite number (NaN, "
                     "Infinity, 1e999) cannot be written back as JSON") from None  # fmt: skip


def _unwritable(members: Any) -> bool:
    """Whether JSON cannot hold ``members`` as read: a NaN or an Infinity among them."""
    from ..read.json import NonFinite

    def literal(value: Any) -> bool:  # NaN or Infinity as the input wrote it (not JSON)
        if isinstance(value, dict):
            return any(literal(v) for v in value.values())
        if isinstance(value, list):
            return any(literal(v) for v in value)
        return isinstance(value, NonFinite)

    try:
        text = json.dumps(members, allow_nan=False)
    except (TypeError, ValueError):
        return True
    # a literal is written as the string of its name: only then look for one
    return any(f'"{x}"' in text for x in _LITERALS) and literal(members)


def collection_members(inputs: list[Input]) -> tuple[dict[str, Any], str | None]:
    """The output FeatureCollection's own members: those of the inputs' collections (a
    ``name``, a ``crs``, foreign members) when every input has the same, else none and a
    warning (the coordinates of one input need not be in another's ``crs``)."""
    tops = [built.members for built in inputs]
    if not tops or all(not t for t in tops):
        return {}, None
    if any(t != tops[0] for t in tops[1:]):
        keys = ", ".join(sorted({k for t in tops for k in t}))
        return {}, f"warning: the inputs' own collection members ({keys}) differ: none written"
    if _unwritable(tops[0]):
        _refuse(inputs[0], _bad_place(tops[0], "$"))
    return tops[0], None


_LITERALS = ("NaN", "Infinity", "-Infinity")


def curves_in(node: Node | None) -> list[Built]:
    """The curves of a geometry in the order of its coordinates."""
    if node is None:
        return []
    kind, parts = node.kind, node.parts
    if kind in POINTS:
        return []
    if kind == "GeometryCollection":
        return [c for m in parts for c in curves_in(m)]
    if kind == "LineString":
        return [] if isinstance(parts, list) else [parts]
    if kind == "MultiLineString":
        return list(parts)
    if kind == "Polygon":
        return [r.curve for r in parts]
    return [r.curve for p in parts for r in p]
