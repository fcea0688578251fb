"""Shapes stay shapes: polygons with holes, MultiPolygons, features, winding, WKT, roles.

Expected values come from shapely reading the outputs back (validity,
orientation, areas), from the inputs written here by hand, and from the
library's own area of each ring taken from ``check`` (Green's theorem on the
exact Beziers) against shapely's area of the written polygon (the shoelace
formula on the polyline): two different computations.
"""

from __future__ import annotations

import json

import numpy as np
import pytest
import shapely
import shapely.geometry
import shapely.wkt
from conftest import SAMPLES, invoke, parse_path, subpaths

SQUARE = [[0, 0], [10, 0], [10, 10], [0, 10], [0, 0]]
HOLE = [[3, 3], [3, 7], [7, 7], [7, 3], [3, 3]]  # clockwise, as RFC 7946 wants it
ISLAND = [[20, 0], [24, 0], [24, 4], [20, 4], [20, 0]]
LINE = [[0, 20], [5, 22], [10, 20], [15, 22]]


def feature(geometry, **members):
    return {"type": "Feature", **members, "geometry": geometry}


def collection(*features, **members):
    return json.dumps({"type": "FeatureCollection", **members, "features": list(features)})


COUNTRY = collection(
    feature(
        {"type": "MultiPolygon", "coordinates": [[SQUARE, HOLE], [ISLAND]]},
        id="c1",
        properties={"name": "land", "pop": 12, "tags": ["a", "b"]},
        bbox=[0, 0, 24, 10],
        source="survey",
    ),
    feature({"type": "LineString", "coordinates": LINE}, id=2, properties={"name": "road"}),
    feature(None, properties={"name": "nowhere"}),
    feature({"type": "Polygon", "coordinates": [SQUARE[::-1]]}, properties=None),
)


def run_ok(args, stdin=None):
    run = invoke(args, stdin)
    assert run.code == 0, run.err
    return run


# ----------------------------------------------------------------------------- drawing units


def test_a_multipolygon_is_one_path_of_all_its_rings_with_evenodd():
    from xml.etree import ElementTree

    run = run_ok(["svg", "-q", "--fill", "red", "-"], COUNTRY)
    svg = "{http://www.w3.org/2000/svg}"
    root = ElementTree.fromstring(run.out)
    elements = [e for e in root.iter(svg + "path")]
    titles = [e.find(svg + "title").text for e in elements]  # type: ignore[union-attr]
    assert titles == ["land", "road", "stdin"]  # the unnamed polygon: the file stem
    rings = subpaths(elements[0].attrib["d"])
    assert len(rings) == 3 and all(parse_path(d)[1] for d in rings)
    assert elements[0].attrib["fill-rule"] == "evenodd"
    assert "fill-rule" not in elements[1].attrib  # a line is not a shape


def test_path_writes_one_line_per_shape():
    run = run_ok(["path", "-q", "-"], COUNTRY)
    got = run.text.splitlines()
    assert [len(subpaths(d)) for d in got] == [3, 1, 1]


def test_a_filled_polygon_leaves_its_hole_open():
    from test_render import Frame, decode_png, render

    doc = collection(feature({"type": "Polygon", "coordinates": [SQUARE, HOLE]}))
    svg = run_ok(["svg", "--fill", "black", "--tension", "0", "-"], doc).out
    image = decode_png(render(svg))
    frame = Frame(svg, image)
    (hole, ring), = [frame.pixels(np.array([[5.0, 5.0], [1.5, 5.0]]))]  # fmt: skip
    dark = (image[..., :3].sum(axis=-1) < 100) & (image[..., 3] > 200)  # opaque black: filled
    assert not dark[int(hole[1]), int(hole[0])], "the hole is filled"
    assert dark[int(ring[1]), int(ring[0])], "the ring between outline and hole is not filled"


# ----------------------------------------------------------------------------- GeoJSON out


def sampled_geojson(text, *options):
    return json.loads(run_ok(["sample", "--format", "geojson", "-q", *options, "-"], text).out)


def test_sample_keeps_features_their_members_and_their_types():
    doc = sampled_geojson(COUNTRY)
    features = doc["features"]
    assert len(features) == 4
    land, road, nowhere, unnamed = features
    assert land["id"] == "c1" and land["source"] == "survey" and "bbox" not in land
    assert land["properties"] == {"name": "land", "pop": 12, "tags": ["a", "b"]}
    assert land["geometry"]["type"] == "MultiPolygon"
    assert [len(p) for p in land["geometry"]["coordinates"]] == [2, 1]  # rings per polygon
    assert (road["id"], road["properties"]) == (2, {"name": "road"})
    assert road["geometry"]["type"] == "LineString"
    assert nowhere == {"type": "Feature", "properties": {"name": "nowhere"}, "geometry": None}
    assert unnamed["properties"] is None and unnamed["geometry"]["type"] == "Polygon"


def test_written_rings_follow_rfc_7946_and_shapely_calls_them_valid():
    doc = sampled_geojson(COUNTRY, "--tolerance", "1e-3")
    land = shapely.geometry.shape(doc["features"][0]["geometry"])
    unnamed = shapely.geometry.shape(doc["features"][3]["geometry"])
    for polygon in [*land.geoms, unnamed]:
        assert polygon.is_valid
        assert shapely.is_ccw(polygon.exterior)  # exterior counterclockwise (y up)
        assert not any(shapely.is_ccw(r) for r in polygon.interiors)  # holes clockwise
    # the input square of the unnamed polygon ran clockwise: it was written backwards
    assert len(land.geoms[0].interiors) == 1


def test_the_written_area_is_the_outline_minus_its_hole():
    doc = collection(feature({"type": "Polygon", "coordinates": [SQUARE, HOLE]}))
    check = json.loads(run_ok(["check", "--format", "json", "-"], doc).out)
    outline, hole = (c["area"] for c in check["curves"])
    written = sampled_geojson(doc, "--tolerance", "1e-6")["features"][0]["geometry"]
    area = shapely.geometry.shape(written).area
    assert area == pytest.approx(outline - hole, rel=1e-5)


def test_a_left_out_ring_leaves_the_rest_of_its_multipolygon():
    degenerate = [[30, 0], [31, 0], [30, 0], [30, 0]]  # two distinct points
    doc = collection(
        feature(
            {"type": "MultiPolygon", "coordinates": [[SQUARE], [degenerate], [ISLAND]]},
            properties={"name": "japan"},
        ),  # fmt: skip
    )
    run = invoke(["sample", "--format", "geojson", "-"], doc)
    assert run.code == 0
    assert len(run.err) == 1 and "left out" in run.err[0] and "japan-2" in run.err[0]
    (f,) = json.loads(run.out)["features"]
    assert f["geometry"]["type"] == "MultiPolygon" and len(f["geometry"]["coordinates"]) == 2


def test_a_hole_whose_outline_is_left_out_goes_with_it():
    degenerate = [[0, 0], [1, 0], [0, 0], [0, 0]]
    doc = collection(
        feature({"type": "Polygon", "coordinates": [degenerate, HOLE]}, properties={"name": "a"}),
        feature({"type": "LineString", "coordinates": LINE}, properties={"name": "b"}),
    )
    run = invoke(["sample", "--format", "geojson", "-"], doc)
    assert run.code == 0 and len(run.err) == 1
    assert [f["properties"]["name"] for f in json.loads(run.out)["features"]] == ["b"]


def test_columns_of_a_feature_of_several_curves_are_one_array_per_curve():
    doc = sampled_geojson(COUNTRY, "--per-segment", "2", "--columns", "s")
    land, road = doc["features"][:2]
    assert land["properties"]["pop"] == 12
    rings = [r for p in land["geometry"]["coordinates"] for r in p]
    assert [len(s) for s in land["properties"]["s"]] == [len(r) for r in rings]
    assert len(road["properties"]["s"]) == len(road["geometry"]["coordinates"])


def test_a_closed_linestring_stays_a_linestring():
    ring = collection(feature({"type": "LineString", "coordinates": SQUARE}, properties={}))
    (f,) = sampled_geojson(ring)["features"]
    assert f["geometry"]["type"] == "LineString"
    assert f["geometry"]["coordinates"][0] == f["geometry"]["coordinates"][-1]


# ----------------------------------------------------------------------------- WKT out


def test_wkt_is_one_geometry_that_shapely_reads_with_its_holes():
    text = run_ok(["sample", "--format", "wkt", "-q", "-"], COUNTRY).text
    g = shapely.wkt.loads(text)
    assert g.geom_type == "GeometryCollection"
    assert [m.geom_type for m in g.geoms] == ["MultiPolygon", "LineString", "Polygon"]
    assert len(g.geoms[0].geoms[0].interiors) == 1 and g.geoms[0].is_valid


def test_wkt_of_one_polygon_with_a_hole_is_a_polygon():
    doc = collection(feature({"type": "Polygon", "coordinates": [SQUARE, HOLE]}))
    g = shapely.wkt.loads(run_ok(["sample", "--format", "wkt", "-"], doc).text)
    assert g.geom_type == "Polygon" and len(g.interiors) == 1 and g.is_valid
    assert shapely.is_ccw(g.exterior) and not shapely.is_ccw(g.interiors[0])


# ----------------------------------------------------------------------------- CSV shapes


def test_the_glyph_is_one_shape_and_its_counters_are_holes():
    check = json.loads(run_ok(["check", "--format", "json", str(SAMPLES / "glyph-B.csv")]).out)
    roles = {c["name"]: (c["polygon"], c["ring"]) for c in check["curves"]}
    assert roles == {"B-1": ("B", "interior"), "B-2": ("B", "interior"), "B-3": ("B", "exterior")}
    (polygon,) = check["polygons"]
    assert (polygon["name"], polygon["simple"], len(polygon["rings"])) == ("B", True, 3)
    written = json.loads(
        run_ok(["sample", "--format", "geojson", str(SAMPLES / "glyph-B.csv")]).out
    )
    (f,) = written["features"]
    g = shapely.geometry.shape(f["geometry"])
    assert g.geom_type == "Polygon" and len(g.interiors) == 2 and g.is_valid


def test_a_shape_column_nests_islands_in_lakes_into_a_multipolygon():
    rows = ["shape,curve,x,y"]
    for name, ring in (("lake", HOLE), ("outline", SQUARE), ("islet", [[4, 4], [6, 4], [5, 6]])):
        rows += [f"country,{name},{x},{y}" for x, y in ring]
    text = "\n".join(rows) + "\n"
    check = json.loads(run_ok(["check", "--format", "json", "-"], text).out)
    roles = {c["name"]: c["ring"] for c in check["curves"]}
    assert roles == {"lake": "interior", "outline": "exterior", "islet": "exterior"}
    (f,) = json.loads(run_ok(["sample", "--format", "geojson", "-"], text).out)["features"]
    g = shapely.geometry.shape(f["geometry"])
    assert f["properties"] == {"name": "country"} and g.geom_type == "MultiPolygon"
    assert sorted(len(p.interiors) for p in g.geoms) == [0, 1] and g.is_valid
    assert len(run_ok(["path", "-"], text).text.splitlines()) == 1


def test_a_json_shape_key_makes_rings_of_one_shape():
    doc = [
        {"name": "out", "shape": "s", "points": SQUARE[:-1]},
        {"name": "in", "shape": "s", "points": HOLE[:-1]},
        {"name": "other", "points": LINE},
    ]
    lines = run_ok(["path", "-"], json.dumps(doc)).text.splitlines()
    assert [len(subpaths(d)) for d in lines] == [2, 1]


# ----------------------------------------------------------------------------- between curves


def dense(text: str) -> list:
    """Each curve of a check input sampled densely, as shapely lines (an independent look)."""
    out = run_ok(["sample", "--per-segment", "400", "--format", "json", "--precision", "12", "-"],
                 text)  # fmt: skip
    return [shapely.LineString(c["points"]) for c in json.loads(out.out)]


CROSSING = json.dumps(
    [
        {"name": "a", "points": [[0, 0], [1, 1], [2, 0], [3, 1]]},
        {"name": "b", "points": [[0, 1], [1, 0], [2, 1], [3, 0]]},
        {"name": "far", "points": [[0, 5], [1, 6], [2, 5]]},
    ]
)


def test_check_reports_where_two_curves_cross():
    doc = json.loads(run_ok(["check", "--format", "json", "-"], CROSSING).out)
    (pair,) = doc["intersections"]
    assert pair["curves"] == ["a", "b"]
    got = np.array(sorted(pair["points"]))
    a, b, _ = dense(CROSSING)
    want = np.array(sorted(shapely.get_coordinates(a.intersection(b)).tolist()))
    assert got.shape == want.shape == (3, 2)
    np.testing.assert_allclose(got, want, atol=1e-6)
    np.testing.assert_allclose(got[:, 1], 0.5, atol=1e-12)  # the curves mirror in y = 0.5


def test_require_disjoint_fails_when_two_curves_cross_and_passes_when_apart():
    run = invoke(["check", "--require", "disjoint", "-"], CROSSING)
    assert run.code == 1
    assert run.err == ["cardinal: <stdin>: curves 'a' and 'b' cross or touch"]
    assert "between curves (<stdin>): 1 pair cross or touch" in run.text
    apart = json.dumps([json.loads(CROSSING)[0], json.loads(CROSSING)[2]])
    run = invoke(["check", "--require", "disjoint", "--format", "json", "-"], apart)
    assert run.code == 0 and json.loads(run.out)["intersections"] == []


def test_curves_that_touch_are_not_disjoint():
    # two unit squares sharing an edge: the curves touch where the corners meet
    left = {"name": "l", "points": [[0, 0], [1, 0], [1, 1], [0, 1]], "closed": True}
    right = {"name": "r", "points": [[1, 0], [2, 0], [2, 1], [1, 1]], "closed": True}
    run = invoke(["check", "--require", "disjoint", "--tension", "0", "-"],
                 json.dumps([left, right]))  # fmt: skip
    assert run.code == 1


def test_a_hole_crossing_its_outline_makes_the_polygon_not_simple():
    poking = [[8, 3], [8, 7], [12, 7], [12, 3], [8, 3]]  # reaches outside the square
    doc = collection(feature({"type": "Polygon", "coordinates": [SQUARE, poking]},
                             properties={"name": "bad"}))  # fmt: skip
    out = json.loads(run_ok(["check", "--format", "json", "-"], doc).out)
    (polygon,) = out["polygons"]
    assert polygon["simple"] is False and len(polygon["intersections"]) == 2
    assert all(c["simple"] for c in out["curves"])  # each ring alone is simple
    run = invoke(["check", "--require", "simple", "-"], doc)
    assert run.code == 1
    assert run.err == ["cardinal: <stdin>: polygon 'bad' is not simple (self-intersection)"]
    good = collection(feature({"type": "Polygon", "coordinates": [SQUARE, HOLE]}))
    assert invoke(["check", "--require", "simple", "-"], good).code == 0


# ----------------------------------------------------------------------------- real coastlines

JAPAN = SAMPLES / "gis" / "japan.geojson"  # Natural Earth 1:10m: 109 islands, one MultiPolygon
ADRIATIC = SAMPLES / "gis" / "adriatic.geojson"


def input_rings(path) -> dict[str, shapely.LinearRing]:
    """The input rings by the names cardinal gives them, read here with shapely."""
    check = json.loads(run_ok(["check", "-q", "--format", "json", "--tension", "0", str(path)]).out)
    names = [c["name"] for c in check["curves"]]
    doc = json.loads(path.read_text())
    rings = []
    for f in doc["features"]:
        g = shapely.geometry.shape(f["geometry"])
        for polygon in getattr(g, "geoms", [g]):
            rings += [polygon.exterior, *polygon.interiors]
    kept = [r for r in rings if len(set(r.coords)) >= 3]  # cardinal leaves out the others
    assert len(kept) == len(names)
    return dict(zip(names, kept, strict=True))


def test_smoothed_islands_that_touch_are_kept_apart_on_real_data():
    rings = input_rings(JAPAN)
    plain = json.loads(run_ok(["check", "-q", "--format", "json", str(JAPAN)]).out)
    crossing = [tuple(p["curves"]) for p in plain["intersections"]]
    apart = [(a, b) for a, b in crossing if rings[a].distance(rings[b]) > 0]
    assert apart, "the smoothed islands should touch somewhere without --keep-simple"
    kept = json.loads(run_ok(["check", "-q", "--format", "json", "--keep-simple", str(JAPAN)]).out)
    left = [tuple(p["curves"]) for p in kept["intersections"]]
    # what still meets met in the input already (islands that share a point in the data)
    assert all(rings[a].intersects(rings[b]) for a, b in left)
    assert not set(apart) & set(left)
    relaxed = {c["name"] for c in kept["curves"] if c.get("relaxed")}
    assert {a for a, _ in apart} | {b for _, b in apart} <= relaxed


def test_the_adriatic_keeps_its_holes_and_its_left_out_vatican_is_said():
    run = invoke(["sample", "--format", "geojson", "--tolerance", "1e-4", str(ADRIATIC)])
    assert run.code == 0
    assert len(run.err) == 2 and all("2 distinct points" in e for e in run.err)  # Vatican
    features = json.loads(run.out)["features"]
    assert [f["properties"]["name"] for f in features] == ["Italy", "San Marino", "Croatia",
                                                            "Slovenia"]  # fmt: skip
    assert [f["id"] for f in features] == ["380", "674", "191", "705"]
    italy = shapely.geometry.shape(features[0]["geometry"])
    assert italy.geom_type == "MultiPolygon"
    holes = [len(p.interiors) for p in italy.geoms]
    assert sum(holes) == 1  # San Marino's; the Vatican's has 2 distinct points, as the Vatican


# ----------------------------------------------------------------------------- edge cases


def test_columns_of_a_ring_in_a_geometry_collection_follow_its_written_order():
    clockwise = SQUARE[::-1]  # written backwards (RFC 7946), and its columns with it
    doc = collection(feature({"type": "GeometryCollection", "geometries": [
        {"type": "Polygon", "coordinates": [clockwise]}]}, properties={}))  # fmt: skip
    (f,) = sampled_geojson(doc, "--per-segment", "1", "--columns", "segment")["features"]
    ring = f["geometry"]["geometries"][0]["coordinates"][0]
    assert shapely.is_ccw(shapely.LinearRing(ring))
    # the segment numbers run backwards with the ring: 3, 2, 1, 0 then the closing 0 of 3
    assert f["properties"]["segment"] == [3, 3, 2, 1, 0]


def test_the_curvature_of_a_ring_written_backwards_is_signed_as_written():
    """A square given clockwise is written counterclockwise (RFC 7946): the same ring, point
    for point, as the square given counterclockwise, so the same columns.  Expected by
    hand: a counterclockwise ring turns left, its curvature positive all round."""
    clockwise, anticlockwise = SQUARE[::-1], SQUARE
    got = []
    for ring in (clockwise, anticlockwise):
        doc = collection(feature({"type": "Polygon", "coordinates": [ring]}, properties={}))
        (f,) = sampled_geojson(doc, "--columns", "curvature")["features"]
        got.append((f["geometry"], f["properties"]["curvature"]))
    assert got[0] == got[1]
    assert min(got[0][1]) > 0


def test_a_polygon_beside_a_line_of_its_feature_has_a_name_of_its_own():
    """A GeometryCollection of a LineString and a Polygon, in a feature named ``gc``: the
    line is ``gc``, the polygon's ring ``gc-2``, and the polygon is named as its ring, not
    as the line (check's ``polygons`` would point at the wrong curve)."""
    doc = collection(feature({"type": "GeometryCollection", "geometries": [
        {"type": "LineString", "coordinates": [[0, 0], [1, 1], [2, 0]]},
        {"type": "Polygon", "coordinates": [SQUARE]}]}, properties={"name": "gc"}))  # fmt: skip
    report = json.loads(run_ok(["check", "--format", "json", "-"], doc).text)
    assert [c["name"] for c in report["curves"]] == ["gc", "gc-2"]
    (polygon,) = report["polygons"]
    assert polygon["name"] == "gc-2" and [r["name"] for r in polygon["rings"]] == ["gc-2"]


def test_a_ring_read_open_is_closed_once():
    doc = collection(feature({"type": "Polygon", "coordinates": [SQUARE]}))
    text = run_ok(["sample", "--open", "--format", "wkt", "--per-segment", "1", "-"], doc).text
    g = shapely.wkt.loads(text)
    coords = list(g.exterior.coords)
    assert coords[0] == coords[-1] and coords[-1] != coords[-2]  # no repeated vertex


def test_a_json_shape_ring_cannot_be_open():
    doc = [{"shape": "s", "closed": False, "points": SQUARE[:-1]}]
    run = invoke(["path", "-"], json.dumps(doc))
    assert run.code == 2 and run.err == [
        'cardinal: <stdin>: $[0].closed: a ring of a "shape" is closed: drop "closed": false'
    ]


def test_a_hole_of_a_left_out_outline_goes_with_it_in_a_csv_shape():
    # the outline's tension overflows its control points: the library refuses it
    rows = ["shape,curve,x,y,tension", "s,hole,3,3,1", "s,hole,3,7,1", "s,hole,7,7,1"]
    rows += ["s,hole,7,3,1", "s,outline,0,0,1e300", "s,outline,10,0,1e300", "s,outline,10,10,1"]
    rows += ["s,outline,0,10,1", "t,other,20,0,1", "t,other,24,0,1", "t,other,22,3,1"]
    run = invoke(["sample", "--format", "geojson", "-"], "\n".join(rows) + "\n")
    assert run.code == 0 and len(run.err) == 1 and "'outline'" in run.err[0]
    names = [f["properties"]["name"] for f in json.loads(run.out)["features"]]
    assert names == ["t"]  # the hole did not become a filled polygon


def test_a_property_json_cannot_hold_is_refused_before_anything_is_written():
    doc = '{"type": "Feature", "properties": {"a": NaN}, "geometry": {"type": "LineString", ' \
          '"coordinates": [[0, 0], [1, 1], [2, 0]]}}'  # fmt: skip
    run = invoke(["sample", "--format", "geojson", "-"], doc)
    assert run.code == 2 and run.out == b""
    assert run.err == ["cardinal: <stdin>: $.properties.a: a member that is not a finite number "
                       "(NaN, Infinity, 1e999) cannot be written back as JSON"]  # fmt: skip
    deep = doc.replace('{"a": NaN}', '{"a": 1, "b c": [2, {"d": 1e999}]}')
    assert invoke(["sample", "--format", "geojson", "-"], deep).err == [
        'cardinal: <stdin>: $.properties["b c"][1].d: a member that is not a finite number '
        "(NaN, Infinity, 1e999) cannot be written back as JSON"]  # fmt: skip
    assert invoke(["path", "-"], doc).code == 0  # the other commands do not write it
    wkt = invoke(["sample", "--format", "wkt", "-"], doc)  # nor does WKT: no members
    assert wkt.code == 0 and shapely.wkt.loads(wkt.out.decode()).geom_type == "LineString"


@pytest.mark.parametrize(
    ("rings", "problem"),
    [
        ([("o", SQUARE[:-1]), ("h", [[10.5, 4], [11, 5], [10.5, 6]])], "Nested shells"),
        ([("o", SQUARE[:-1]), ("h", [[3, 3], [3, 7], [7, 7], [7, 3]]),
          ("i", [[4, 4], [4, 6], [6, 6], [6, 4]])], None),  # an island in a lake: valid
    ],
)  # fmt: skip
def test_a_polygon_is_simple_only_when_geos_calls_it_valid(rings, problem):
    # the smoothed outline swallows ring h whole: a MultiPolygon of nested shells
    text = "shape,curve,x,y\n" + "".join(f"S,{n},{x},{y}\n" for n, r in rings for x, y in r)
    (polygon,) = json.loads(run_ok(["check", "--format", "json", "-"], text).out)["polygons"]
    assert polygon["problem"] == problem and polygon["simple"] is (problem is None)
    written = shapely.wkt.loads(run_ok(["sample", "--format", "wkt", "-"], text).text)
    assert written.is_valid is (problem is None)  # what check says is what shapely finds


@pytest.mark.parametrize("fmt", ["csv", "json"])
def test_csv_and_json_samples_read_back_as_the_same_shapes(fmt):
    text = run_ok(["sample", "--format", fmt, "--per-segment", "2", "-"], COUNTRY).text
    check = json.loads(run_ok(["check", "--format", "json", "-"], text).out)
    roles = [(c["polygon"], c["ring"]) for c in check["curves"] if "polygon" in c]
    assert roles == [("land", "exterior"), ("land", "interior"), ("land", "exterior"),
                     ("stdin", "exterior")]  # fmt: skip
    assert [len(subpaths(d)) for d in run_ok(["path", "-"], text).text.splitlines()] == [3, 1, 1]


def test_two_features_of_one_name_are_two_shapes_named_as_their_rings():
    square = {"type": "Polygon", "coordinates": [SQUARE]}
    doc = collection(feature(square, properties={"name": "X"}),
                     feature(square, properties={"name": "X"}))  # fmt: skip
    out = json.loads(run_ok(["check", "--format", "json", "-"], doc).out)
    assert [(c["name"], c["polygon"]) for c in out["curves"]] == [("X", "X"), ("X-2", "X-2")]
    assert [p["name"] for p in out["polygons"]] == ["X", "X-2"]
