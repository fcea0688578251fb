"""GeoJSON input: the lines and rings of geometries, features and collections.

Notation: ``p`` points ``(n, 2)``: positions with their z (and anything after
it) dropped.

Decisions:

* LineString: one curve, closed when it ends where it starts.  Polygon: each
  ring is a closed curve; holes are named ``<polygon>-hole-1``, ...  The Multi
  forms and GeometryCollection give their members in order.
* A Feature's curves take ``properties.name`` (a string, or a number written
  as JSON); several curves of one name become ``name``, ``name-2``, ...
* Point and MultiPoint are errors: every geometry in the input must give a
  curve.  A Feature whose geometry is null (valid GeoJSON) and an empty
  geometry have no curve: in a collection they are left out with a warning
  (an error with ``--strict``), alone they are an error
  (:mod:`cli.read.finish`).  A Feature without a ``geometry`` member is
  invalid GeoJSON, an error.
* GeoJSON carries no tangents, tension or bias.
"""

from __future__ import annotations

import json

import numpy as np

from ..names import quote
from .json import Doc, describe, fail, positions
from .model import Raw, ReadOptions

_CURVES = ("LineString", "MultiLineString", "Polygon", "MultiPolygon")
TYPES = (*_CURVES, "GeometryCollection", "Point", "MultiPoint", "Feature", "FeatureCollection")


def is_geojson(value: object) -> bool:
    """A JSON object whose ``type`` is a GeoJSON type."""
    return isinstance(value, dict) and value.get("type") in TYPES


def read(doc: Doc, options: ReadOptions) -> list[Raw]:
    """The curves of a GeoJSON document, in document order."""
    if options.need_tangents:
        fail(doc, "$", 'GeoJSON has no given tangents (use CSV tx, ty or JSON "tangents")')
    if not is_geojson(doc.value):
        fail(doc, "$", f"expected a GeoJSON object with a GeoJSON type, got {_kind(doc.value)}")
    out: list[Raw] = []
    _object(doc, doc.value, "$", out)
    if not out:
        fail(doc, "$", "no curves (an empty collection)")
    return out


def _kind(value: object) -> str:
    if isinstance(value, dict):
        t = value.get("type")
        return "an object with no type" if t is None else f"type {_text(t)}"
    return describe(value)


def _text(value: object) -> str:
    return quote(value) if isinstance(value, str) else describe(value)


def _member(doc: Doc, obj: dict[str, object], key: str, path: str) -> list[object]:
    value = obj.get(key)
    if not isinstance(value, list):
        fail(doc, path, f'expected "{key}" to be an array, got {describe(value)}')
    return value


def _object(doc: Doc, obj: object, path: str, out: list[Raw]) -> None:
    if not isinstance(obj, dict):
        fail(doc, path, f"expected a GeoJSON object, got {describe(obj)}")
    kind = obj.get("type")
    if kind == "FeatureCollection":
        for i, feature in enumerate(_member(doc, obj, "features", path)):
            where = f"{path}.features[{i}]"
            if not isinstance(feature, dict) or feature.get("type") != "Feature":
                fail(doc, where, f"expected a Feature, got {_kind(feature)}")
            _object(doc, feature, where, out)
    elif kind == "Feature":
        geometry = obj.get("geometry")
        if "geometry" not in obj:  # invalid GeoJSON
            fail(doc, f"{path}.geometry", "no geometry (null), so no coordinates")
        if geometry is None:  # valid GeoJSON: a feature without a place (cli.read.finish)
            where = f"{path}.geometry"
            out.append(
                Raw(
                    np.zeros((0, 2)),
                    where,
                    _name(obj),
                    absent="no geometry (null), so no coordinates",
                )
            )
            return
        _geometry(doc, geometry, f"{path}.geometry", _name(obj), out)
    else:
        _geometry(doc, obj, path, None, out)


def _name(feature: dict[str, object]) -> str | None:
    props = feature.get("properties")
    name = props.get("name") if isinstance(props, dict) else None
    if isinstance(name, str):
        return name or None
    if isinstance(name, int | float) and not isinstance(name, bool):
        return json.dumps(name)
    return None


def _geometry(doc: Doc, g: object, path: str, name: str | None, out: list[Raw]) -> None:
    if not isinstance(g, dict):
        fail(doc, path, f"expected a geometry object, got {describe(g)}")
    kind = g.get("type")
    if kind == "GeometryCollection":
        for i, member in enumerate(_member(doc, g, "geometries", path)):
            _geometry(doc, member, f"{path}.geometries[{i}]", name, out)
        return
    if kind in ("Point", "MultiPoint"):
        fail(doc, path, f"a {kind} has no curve (use LineString or Polygon)")
    if not isinstance(kind, str) or kind not in _CURVES:
        what = "no type" if kind is None else f"type {_text(kind)}"
        fail(doc, path, f"expected a GeoJSON geometry, got {what}")
    where = f"{path}.coordinates"
    coords = _member(doc, g, "coordinates", path)
    if not coords:  # an empty geometry: no curve (cli.read.finish)
        out.append(Raw(np.zeros((0, 2)), where, name, absent=f"a {kind} with no coordinates"))
        return
    parts: list[tuple[object, str]] = [(coords, where)]
    if kind.startswith("Multi"):
        parts = [(part, f"{where}[{i}]") for i, part in enumerate(coords)]
    for part, at in parts:
        if kind.endswith("Polygon"):
            _polygon(doc, part, at, name, out)
        else:
            out.append(Raw(positions(doc, part, at, None), at, name))


def _polygon(doc: Doc, rings: object, path: str, name: str | None, out: list[Raw]) -> None:
    if not isinstance(rings, list):
        fail(doc, path, f"expected the rings of a Polygon, got {describe(rings)}")
    if not rings:
        fail(doc, path, "a Polygon with no rings")
    outer = len(out)
    for k, ring in enumerate(rings):
        where = f"{path}[{k}]"
        hole = (outer, k) if k else None
        out.append(
            Raw(positions(doc, ring, where, None), where, None if k else name, True, hole=hole)
        )
