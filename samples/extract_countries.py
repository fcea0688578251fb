"""Extract a few country outlines from Natural Earth (npm ``world-atlas``) into ``samples/``.

Run once, by hand (no make target runs it; its outputs are committed)::

    mkdir -p build/extract && (cd build/extract && npm install world-atlas@2.0.2)
    .venv/bin/python samples/extract_countries.py \
        build/extract/node_modules/world-atlas/countries-50m.json samples
    .venv/bin/python samples/extract_countries.py \
        build/extract/node_modules/world-atlas/countries-10m.json samples

The 1:50m file gives the single outlines below (``COUNTRIES``); the 1:10m
file gives ``gis/adriatic.geojson`` and ``gis/japan.geojson``
(``COLLECTIONS``): whole countries as they are,
each a Feature with its ``id`` (ISO 3166 numeric) and every polygon with its
holes (Italy's are San Marino and the Vatican, which are features of their
own), islands close to the coast and to each other.

``countries-50m.json`` is TopoJSON: each arc is a list of quantised positions,
delta-encoded after the first, mapped to degrees by ``transform``; a geometry
lists its rings as arc indices (``~i`` is arc ``i`` reversed), and consecutive
arcs of a ring share their joining position.  The script decodes that itself
(no topojson-client), keeps the largest polygons of each country as closed
rings (outer rings only: holes such as San Marino are left out), rounds to
1e-4 degrees (about 11 m) and drops repeated consecutive positions.

Notation: ``p`` points (longitude, latitude in degrees).
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

# country name -> (output file, how many of its largest polygons to keep)
COUNTRIES = {
    "Italy": ("italy.geojson", 1),
    "Iceland": ("iceland.geojson", 1),
    "Greece": ("greece.json", 4),
}
DIGITS = 4
COLLECTIONS = [
    ("gis/adriatic.geojson", ["Italy", "San Marino", "Vatican", "Croatia", "Slovenia"]),
    ("gis/japan.geojson", ["Japan"]),  # islands that touch once smoothed
]


def arcs_in_degrees(topology: dict) -> list[list[tuple[float, float]]]:
    """Every arc of the topology as absolute positions in degrees."""
    (sx, sy), (tx, ty) = topology["transform"]["scale"], topology["transform"]["translate"]
    arcs = []
    for arc in topology["arcs"]:
        x = y = 0
        p = []
        for dx, dy in arc:
            x, y = x + dx, y + dy
            p.append((x * sx + tx, y * sy + ty))
        arcs.append(p)
    return arcs


def ring_points(ring: list[int], arcs: list[list[tuple[float, float]]]) -> list[list[float]]:
    """One ring: its arcs joined (each shared joint once), rounded, repeats dropped, open."""
    p: list[tuple[float, float]] = []
    for index in ring:
        arc = arcs[index] if index >= 0 else arcs[~index][::-1]
        p.extend(arc if not p else arc[1:])
    rounded = [[round(x, DIGITS), round(y, DIGITS)] for x, y in p]
    kept = [q for j, q in enumerate(rounded) if j == 0 or q != rounded[j - 1]]
    while len(kept) > 1 and kept[-1] == kept[0]:
        kept.pop()
    return kept


def shoelace(p: list[list[float]]) -> float:
    """The absolute area of a closed ring (degrees squared), to rank polygons."""
    n = len(p)
    return abs(sum(p[j][0] * p[(j + 1) % n][1] - p[(j + 1) % n][0] * p[j][1] for j in range(n)))


def outer_rings(geometry: dict, arcs: list[list[tuple[float, float]]]) -> list[list[list[float]]]:
    """The outer ring of every polygon of a (Multi)Polygon geometry, largest first."""
    polygons = geometry["arcs"] if geometry["type"] == "MultiPolygon" else [geometry["arcs"]]
    rings = [ring_points(polygon[0], arcs) for polygon in polygons]
    return sorted(rings, key=shoelace, reverse=True)


def write(name: str, filename: str, rings: list[list[list[float]]], folder: Path) -> None:
    if filename.endswith(".geojson"):
        (ring,) = rings
        geometry = {"type": "Polygon", "coordinates": [ring + [ring[0]]]}
        doc: object = {"type": "Feature", "properties": {"name": name}, "geometry": geometry}
    else:  # several islands: the JSON list of curves (one object per ring)
        doc = [
            {"name": f"{name}-{j + 1}", "closed": True, "points": ring}
            for j, ring in enumerate(rings)
        ]
    text = json.dumps(doc, separators=(",", ":"))
    (folder / filename).write_text(text + "\n", encoding="utf-8")
    print(f"{filename}: {len(rings)} rings, {sum(len(r) for r in rings)} points")


def feature(geometry: dict, arcs: list[list[tuple[float, float]]]) -> dict:
    """A country as a GeoJSON Feature: every polygon, with its holes, rings closed."""
    polygons = geometry["arcs"] if geometry["type"] == "MultiPolygon" else [geometry["arcs"]]
    coordinates = []
    for polygon in polygons:
        rings = [ring_points(ring, arcs) for ring in polygon]
        coordinates.append([ring + [ring[0]] for ring in rings])
    shape = {"type": "MultiPolygon", "coordinates": coordinates}
    if len(coordinates) == 1:
        shape = {"type": "Polygon", "coordinates": coordinates[0]}
    return {"type": "Feature", "id": geometry["id"], "properties": dict(geometry["properties"]),
            "geometry": shape}  # fmt: skip


def main(source: str, folder: str) -> None:
    topology = json.loads(Path(source).read_text(encoding="utf-8"))
    arcs = arcs_in_degrees(topology)
    by_name = {g["properties"]["name"]: g for g in topology["objects"]["countries"]["geometries"]}
    if "10m" in Path(source).name:
        for filename, names in COLLECTIONS:
            features = [feature(by_name[n], arcs) for n in names]
            doc = {"type": "FeatureCollection", "features": features}
            (Path(folder) / filename).write_text(json.dumps(doc, separators=(",", ":")) + "\n")
            print(f"{filename}: {len(names)} features")
        return
    for name, (filename, keep) in COUNTRIES.items():
        write(name, filename, outer_rings(by_name[name], arcs)[:keep], Path(folder))


if __name__ == "__main__":
    main(*sys.argv[1:])
