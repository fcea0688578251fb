"""GeoJSON input: the lines and rings of geometries, features and collections.

Notation: ``p`` points ``(n, 2)``: positions with their z (and anything after
it) dropped.

Decisions:

* LineString: one curve, closed when it ends where it starts.  Polygon: each
  ring is a closed curve; holes are named ``<polygon>-hole-1``, ...  The Multi
  forms and GeometryCollection give their members in order.  A Polygon and a
  MultiPolygon are one :class:`~cli.read.model.Unit` each: drawn as one
  path, their rings exterior (the first of each polygon) or interior.
* The structure is kept (:class:`~cli.read.model.Feature`): ``sample
  --format geojson`` writes each feature back with its members (``id``,
  ``properties``, foreign members; not ``bbox``, which smoothing changes) and
  its geometry's types.
* A Feature's curves take ``properties.name`` (a string, or a number written
  as JSON); several curves of one name become ``name``, ``name-2``, ...
* A Feature whose geometry is null (valid GeoJSON), one without a
  ``geometry`` member (invalid, but met in the wild: read as null), an empty
  geometry and a Point or MultiPoint have no curve: in a collection they are
  not drawn, with a warning (an error with ``--strict``), and ``sample
  --format geojson|wkt`` writes them back as they came (a point's x and y);
  an input with no curve at all is an error (:mod:`cli.read.finish`).  Real
  layers mix points of interest into their lines and polygons, and failing
  the whole file for one of them helped no one.
* A Feature without ``properties`` is written back with ``"properties":
  null``, which RFC 7946 requires.  A FeatureCollection's own members (its
  ``name``, a ``crs``, foreign members; not ``bbox``) are written back on the
  output's collection (:attr:`~cli.read.model.Curves.members`): a projected layer keeps its
  ``crs``, which GDAL reads.
* GeoJSON carries no tangents, tension or bias.
"""

from __future__ import annotations

import json

import numpy as np

from ..names import quote
from .coordinates import Parsed
from .json import Doc, coordinate, describe, fail, number, positions
from .model import (
    CURVES,
    EXTERIOR,
    GEOJSON_TYPES,
    INTERIOR,
    POINTS,
    Feature,
    Geometry,
    Raw,
    ReadOptions,
)

_NO_CURVE = " has no curve (use LineString or Polygon)"


def is_geojson(value: object) -> bool:
    """A JSON object whose ``type`` is a GeoJSON type."""
    return isinstance(value, dict) and value.get("type") in GEOJSON_TYPES


def read(doc: Doc, options: ReadOptions) -> tuple[list[Raw], list[Feature], dict[str, object]]:
    """The curves of a GeoJSON document, in document order, its features, and a
    FeatureCollection's own members (module notes)."""
    if options.need_tangents:
        fail(doc, "$", 'GeoJSON has no given tangents (use CSV tx, ty or JSON "tangents")')
    if not is_geojson(doc.value):
        fail(doc, "$", f"expected a GeoJSON object with a GeoJSON type, got {_kind(doc.value)}")
    out: list[Raw] = []
    features: list[Feature] = []
    _object(doc, doc.value, "$", out, features)
    if not out:
        fail(doc, "$", "no curves (an empty collection)")
    points = [r for r in out if r.absent is not None and r.absent.endswith(_NO_CURVE)]
    if len(points) == len(out):  # nothing but points: as a lone Point says
        fail(doc, points[0].where, points[0].absent or "")
    top = doc.value
    members: dict[str, object] = {}
    if isinstance(top, dict) and top.get("type") == "FeatureCollection":
        members = {k: v for k, v in top.items() if k not in ("type", "features", "bbox")}
    return out, features, members


def _kind(value: object) -> str:
    if isinstance(value, dict):
        t = value.get("type")
        return "an object with no type" if t is None else f"type {_text(t)}"
    return describe(value)


def _text(value: object) -> str:
    return quote(value) if isinstance(value, str) else describe(value)


def _member(doc: Doc, obj: dict[str, object], key: str, path: str) -> list[object]:
    if key not in obj:
        fail(doc, path, f'no "{key}" member (an array)')
    value = obj.get(key)
    if not isinstance(value, list):
        fail(doc, path, f'expected "{key}" to be an array, got {describe(value)}')
    return value


def _object(doc: Doc, obj: object, path: str, out: list[Raw], features: list[Feature]) -> None:
    if not isinstance(obj, dict):
        fail(doc, path, f"expected a GeoJSON object, got {describe(obj)}")
    kind = obj.get("type")
    if kind == "FeatureCollection":
        for i, feature in enumerate(_member(doc, obj, "features", path)):
            where = f"{path}.features[{i}]"
            if not isinstance(feature, dict) or feature.get("type") != "Feature":
                fail(doc, where, f"expected a Feature, got {_kind(feature)}")
            _object(doc, feature, where, out, features)
    elif kind == "Feature":
        geometry = obj.get("geometry")
        members = {k: v for k, v in obj.items() if k not in ("geometry", "bbox")}
        if "properties" not in members:  # required by RFC 7946: null, when it has none
            members["properties"] = None
        if geometry is None:  # valid GeoJSON: a feature without a place (cli.read.finish)
            where = f"{path}.geometry"
            said = "geometry (null)" if "geometry" in obj else "geometry member (read as null)"
            out.append(Raw(np.zeros((0, 2)), where, _name(obj),
                           absent=f"no {said}, so no coordinates"))  # fmt: skip
            features.append(Feature(members, None, path))
            return
        features.append(Feature(members, _geometry(doc, geometry, f"{path}.geometry",
                                                   _name(obj), out), path))  # fmt: skip
    else:
        features.append(Feature(None, _geometry(doc, obj, path, None, out), path))


def _name(feature: dict[str, object]) -> str | None:
    props = feature.get("properties")
    name = props.get("name") if isinstance(props, dict) else None
    if isinstance(name, str):
        return name or None
    if isinstance(name, int | float) and not isinstance(name, bool):
        return json.dumps(name)
    return None


_OWN = ("type", "coordinates", "geometries", "bbox")  # a geometry's members that are not foreign


def _geometry(doc: Doc, g: object, path: str, name: str | None, out: list[Raw]) -> Geometry:
    """The geometry ``g`` (its curves appended to ``out``), with its foreign members."""
    got = _shape(doc, g, path, name, out)
    assert isinstance(g, dict)  # _shape refused anything else
    foreign = {k: v for k, v in g.items() if k not in _OWN}
    if foreign:
        got.members = foreign
    return got


def _shape(doc: Doc, g: object, path: str, name: str | None, out: list[Raw]) -> Geometry:
    if not isinstance(g, dict):
        fail(doc, path, f"expected a geometry object, got {describe(g)}")
    kind = g.get("type")
    if kind == "GeometryCollection":
        members = _member(doc, g, "geometries", path)
        if not members and path != "$":  # an empty geometry: no curve (cli.read.finish); the
            # whole document empty is an empty collection (read)
            out.append(Raw(np.zeros((0, 2)), path, name,
                           absent="a GeometryCollection with no geometries"))  # fmt: skip
            return Geometry(kind, [])
        parts = [_geometry(doc, m, f"{path}.geometries[{i}]", name, out)
                 for i, m in enumerate(members)]  # fmt: skip
        return Geometry(kind, parts)
    if kind in POINTS:
        where = f"{path}.coordinates"
        coords = g.get("coordinates")
        if kind == "MultiPoint" or (isinstance(coords, list) and not coords):
            p = positions(doc, _member(doc, g, "coordinates", path), where, None)
        elif not isinstance(coords, list) or len(coords) < 2:
            if isinstance(coords, Parsed):
                got = "an array of positions"
            else:
                got = describe(coords) if not isinstance(coords, list) else "1 value"
            fail(doc, where, f"expected a position [x, y, ...], got {got}")
        else:
            p = np.array([[coordinate(doc, v, f"{where}[{i}]") for i, v in enumerate(coords[:2])]])
            for i, v in enumerate(coords[2:], 2):  # z and beyond: dropped, need only be numbers
                number(doc, v, f"{where}[{i}]")
        out.append(Raw(np.zeros((0, 2)), path, name, absent=f"a {kind}{_NO_CURVE}"))
        return Geometry(kind, p)
    if not isinstance(kind, str) or kind not in CURVES:
        what = "no type" if kind is None else f"type {_text(kind)}"
        fail(doc, path, f"expected a GeoJSON geometry, got {what}")
    where = f"{path}.coordinates"
    coords = g.get("coordinates")
    if isinstance(coords, Parsed):  # parsed at once: positions, so a LineString's
        if kind != "LineString":
            fail(doc, where, f"expected the coordinates of a {kind}")  # read again: said exactly
        out.append(Raw(positions(doc, coords, where, None), where, name))
        return Geometry(kind, len(out) - 1)
    coords = _member(doc, g, "coordinates", path)
    if not coords:  # an empty geometry: no curve (cli.read.finish)
        out.append(Raw(np.zeros((0, 2)), where, name, absent=f"a {kind} with no coordinates"))
        return Geometry(kind, [])
    if kind == "LineString":
        out.append(Raw(positions(doc, coords, where, None), where, name))
        return Geometry(kind, len(out) - 1)
    if kind == "MultiLineString":
        lines = []
        for i, part in enumerate(coords):
            out.append(Raw(positions(doc, part, f"{where}[{i}]", None), f"{where}[{i}]", name))
            lines.append(len(out) - 1)
        return Geometry(kind, lines)
    unit = len(out)  # the number of a unit: the raw index of its first ring
    if kind == "Polygon":
        return Geometry(kind, _polygon(doc, coords, where, name, out, unit, 0, kind))
    polygons = [_polygon(doc, part, f"{where}[{i}]", name, out, unit, i, kind)
                for i, part in enumerate(coords)]  # fmt: skip
    return Geometry(kind, polygons)


def _polygon(
    doc: Doc,
    rings: object,
    path: str,
    name: str | None,
    out: list[Raw],
    unit: int,
    part: int,
    kind: str,
) -> list[int]:
    if not isinstance(rings, list):
        fail(doc, path, f"expected the rings of a Polygon, got {describe(rings)}")
    if not rings:  # an empty part: no curve (cli.read.finish), as an empty geometry
        out.append(Raw(np.zeros((0, 2)), path, name, absent="a Polygon with no rings"))
        return [len(out) - 1]
    outer = len(out)
    for k, ring in enumerate(rings):
        where = f"{path}[{k}]"
        hole = (outer, k) if k else None
        role = INTERIOR if k else EXTERIOR
        out.append(
            Raw(
                positions(doc, ring, where, None),
                where,
                None if k else name,
                True,
                hole=hole,
                unit=unit,
                unit_name=name,
                unit_kind=kind,
                role=role,
                part=part,
            )  # fmt: skip
        )
    return list(range(outer, len(out)))
