"""Collections: a curve that cannot be built is left out with one warning line, unless --strict.

Expected values by hand: the collection below has a rectangle ring (built),
an islet ring of two distinct points (a closed curve needs three) and a
feature whose geometry is null (valid GeoJSON, no curve).
"""

from __future__ import annotations

import json
import re

import pytest
import shapely
import shapely.wkt
from conftest import SAMPLES, invoke

RECTANGLE = [[[0, 0], [4, 0], [4, 3], [0, 3], [0, 0]]]
COLLECTION = json.dumps(
    {
        "type": "FeatureCollection",
        "features": [
            {"type": "Feature", "properties": {"name": "coast"},
             "geometry": {"type": "Polygon", "coordinates": RECTANGLE}},
            {"type": "Feature", "properties": {"name": "islet"},
             "geometry": {"type": "Polygon", "coordinates": [[[5, 5], [6, 5], [5, 5], [5, 5]]]}},
            {"type": "Feature", "properties": {"name": "nothing"}, "geometry": None},
        ],
    }
)  # fmt: skip
WARNINGS = [
    "cardinal: warning: <stdin>: $.features[1].geometry.coordinates[0]: curve 'islet' has 2 "
    "distinct points; a closed curve needs at least 3; left out (--strict makes it an error)",
    "cardinal: warning: <stdin>: $.features[2].geometry: curve 'nothing': no geometry (null), so "
    "no coordinates; nothing to draw (--strict makes it an error)",
]


@pytest.mark.parametrize("command", ["path", "svg", "sample", "check"])
def test_what_cannot_be_built_is_left_out_with_a_warning(command):
    run = invoke([command, "-"], COLLECTION)
    assert run.code == 0, run.err
    assert run.err == WARNINGS
    if command == "path":
        assert len(run.text.splitlines()) == 1  # the coast only
    if command == "check":
        assert run.text.startswith("coast (<stdin>): closed, 4 points, 4 segments")
        assert "islet" not in run.text


def test_sample_writes_the_rest_as_readable_geojson():
    run = invoke(["sample", "--format", "geojson", "-"], COLLECTION)
    assert run.code == 0
    doc = json.loads(run.out)
    # the islet is left out; the feature without a geometry passes through as it came
    assert [f["properties"]["name"] for f in doc["features"]] == ["coast", "nothing"]
    assert shapely.geometry.shape(doc["features"][0]["geometry"]).is_valid
    assert doc["features"][1]["geometry"] is None


@pytest.mark.parametrize("command", ["path", "svg", "sample", "check"])
def test_strict_makes_it_the_error(command):
    run = invoke([command, "--strict", "-"], COLLECTION)
    assert run.code == 2 and run.out == b""
    assert run.err == [
        "cardinal: <stdin>: $.features[1].geometry.coordinates[0]: curve 'islet' has 2 distinct "
        "points; a closed curve needs at least 3"
    ]


def test_quiet_says_nothing_and_a_lone_curve_is_still_an_error():
    assert invoke(["path", "-q", "-"], COLLECTION).err == []
    run = invoke(["path", "-"], "x,y\n0,0\n")
    assert run.code == 2
    assert run.err == ["cardinal: <stdin>:2: curve 'stdin' has 1 distinct point; an open curve "
                       "needs at least 2"]  # fmt: skip


def test_a_curve_the_library_refuses_is_left_out_too():
    # a tension column too large for these coordinates: the curve's control points overflow
    text = "curve,x,y,tension\na,0,0,1\na,1,1,1\na,2,0,1\nb,0,0,1e300\nb,1e10,1,1e300\nb,2e10,0,1\n"
    run = invoke(["path", "-"], text)
    assert run.code == 0 and len(run.text.splitlines()) == 1
    assert (
        len(run.err) == 1
        and "curve 'b'" in run.err[0]
        and run.err[0].endswith("left out (--strict makes it an error)")
    )


def test_reading_and_building_a_collection_make_no_reference_cycles(tmp_path, monkeypatch):
    """The reader pauses the cycle collector and freezes what it made (cli.pipeline):
    that is sound only while reading and building make no cycles, which would then
    outlive their input in a batch."""
    import gc

    from cli import pipeline
    from cli.pipeline import curves_of

    monkeypatch.setattr(pipeline, "_LARGE_INPUT", 0)  # every input: as a large one
    from cli.requests import CurveOptions

    ring = [[0, 0], [9, 0], [9, 9], [0, 9], [0, 0]]
    hole = [[3, 3], [3, 6], [6, 6], [6, 3], [3, 3]]
    features = [
        {"type": "Feature", "id": 7, "properties": {"name": "a", "k": [1, 2]},
         "geometry": {"type": "Polygon", "coordinates": [ring, hole]}},
        {"type": "Feature", "properties": None,
         "geometry": {"type": "MultiPolygon", "coordinates": [[ring], [hole]]}},
        {"type": "Feature", "properties": {}, "geometry": None},
        {"type": "Feature", "properties": {},
         "geometry": {"type": "LineString", "coordinates": [[0, 0], [1, 2], [3, 1]]}},
    ]  # fmt: skip
    path = tmp_path / "c.geojson"
    path.write_text(json.dumps({"type": "FeatureCollection", "features": features}))
    for options in (CurveOptions(warn=False), CurveOptions(warn=False, tension=0.5)):
        curves_of(str(path), options)  # the modules it imports: their garbage made once
        gc.unfreeze()
        gc.collect()
        built = curves_of(str(path), options)
        assert len(built) == 5  # two rings, two polygons, a line; the null left out
        assert gc.isenabled()
        gc.unfreeze()  # what the reader froze, back where the collector looks
        del built
        assert gc.collect() == 0


def test_a_polygon_keeps_its_type_when_a_part_is_left_out():
    """A MultiPolygon whose second part is a ring of two distinct points: that part is left
    out, and check still calls the shape a MultiPolygon, as sample writes it."""
    square = [[0, 0], [4, 0], [4, 3], [0, 3], [0, 0]]
    islet = [[5, 5], [6, 5], [5, 5], [5, 5]]
    hole = [[1, 1], [1, 2], [2, 2], [2, 1], [1, 1]]
    doc = json.dumps({"type": "Feature", "properties": {"name": "m"},
                      "geometry": {"type": "MultiPolygon",
                                   "coordinates": [[square, hole], [islet]]}})  # fmt: skip
    run = invoke(["check", "--format", "json", "-q", "-"], doc)
    assert run.code == 0, run.err
    (polygon,) = json.loads(run.out)["polygons"]
    assert polygon["type"] == "MultiPolygon"
    written = json.loads(invoke(["sample", "--format", "geojson", "-q", "-"], doc).out)
    assert written["features"][0]["geometry"]["type"] == "MultiPolygon"


def test_garbage_made_before_an_input_is_not_kept_by_its_freeze(monkeypatch):
    """The reader freezes what it made (cli.pipeline): a cycle that other code left as
    garbage just before (a run before, in one process) is collected first, not frozen.
    A small input freezes nothing."""
    import gc
    import weakref

    from cli import pipeline
    from cli.pipeline import curves_of
    from cli.requests import CurveOptions

    frozen = gc.get_freeze_count()
    curves_of(str(SAMPLES / "several.csv"), CurveOptions(warn=False))
    assert gc.get_freeze_count() == frozen
    monkeypatch.setattr(pipeline, "_LARGE_INPUT", 0)  # every input: as a large one

    class Cycle:
        def __init__(self) -> None:
            self.me = self

    source = str(SAMPLES / "several.csv")
    curves_of(source, CurveOptions(warn=False))
    left = Cycle()
    gone = weakref.ref(left)
    del left
    curves_of(source, CurveOptions(warn=False))
    gc.collect()  # what is frozen stays: the cycle must have gone before
    assert gone() is None


LINE = {"type": "LineString", "coordinates": [[0, 0], [1, 1], [2, 0]]}
MIXED = json.dumps(
    {
        "type": "FeatureCollection",
        "name": "layer",
        "crs": {"type": "name", "properties": {"name": "urn:ogc:def:crs:EPSG::3857"}},
        "bbox": [0, 0, 2, 1],
        "features": [
            {"type": "Feature", "properties": {"name": "road"}, "geometry": LINE},
            {"type": "Feature", "id": 7, "properties": {"name": "well"},
             "geometry": {"type": "Point", "coordinates": [1.5, 0.25, 30]}},
            {"type": "Feature", "properties": {"name": "stops"},
             "geometry": {"type": "MultiPoint", "coordinates": [[0, 1], [2.5, -1]]}},
            {"type": "Feature", "properties": {"name": "both"},
             "geometry": {"type": "GeometryCollection",
                          "geometries": [{"type": "Point", "coordinates": [9, 9]}, LINE]}},
            {"type": "Feature"},
        ],
    }
)  # fmt: skip


def test_points_among_curves_are_written_back_as_they_came():
    run = invoke(["sample", "--format", "geojson", "-"], MIXED)
    assert run.code == 0, run.err
    assert run.err == [
        "cardinal: warning: <stdin>: $.features[1].geometry: curve 'well': a Point has no curve "
        "(use LineString or Polygon); nothing to draw (--strict makes it an error)",
        "cardinal: warning: <stdin>: $.features[2].geometry: curve 'stops': a MultiPoint has no "
        "curve (use LineString or Polygon); nothing to draw (--strict makes it an error)",
        "cardinal: warning: <stdin>: $.features[3].geometry.geometries[0]: curve 'both': a Point "
        "has no curve (use LineString or Polygon); nothing to draw (--strict makes it an error)",
        "cardinal: warning: <stdin>: $.features[4].geometry: curve 'stdin': no geometry member "
        "(read as null), so no coordinates; nothing to draw (--strict makes it an error)",
    ]
    doc = json.loads(run.out)
    # the collection's own members are kept (a projected layer keeps its crs), not its bbox
    assert doc["name"] == "layer" and doc["crs"]["properties"]["name"].endswith("3857")
    assert "bbox" not in doc
    features = doc["features"]
    assert [f["geometry"] and f["geometry"]["type"] for f in features] == [
        "LineString", "Point", "MultiPoint", "GeometryCollection", None]  # fmt: skip
    assert features[1] == {"type": "Feature", "id": 7, "properties": {"name": "well"},
                           "geometry": {"type": "Point", "coordinates": [1.5, 0.25]}}  # fmt: skip
    assert features[2]["geometry"]["coordinates"] == [[0, 1], [2.5, -1]]
    member = shapely.geometry.shape(features[3]["geometry"])
    assert [g.geom_type for g in member.geoms] == ["Point", "LineString"]
    assert member.geoms[0].equals(shapely.Point(9, 9))
    assert features[4]["properties"] is None  # RFC 7946: a Feature has properties, null here


def test_points_in_wkt_and_in_the_other_commands():
    wkt = invoke(["sample", "--format", "wkt", "-q", "-"], MIXED)
    assert wkt.code == 0
    every = shapely.wkt.loads(wkt.out.decode())
    assert [g.geom_type for g in every.geoms] == [
        "LineString", "Point", "MultiPoint", "GeometryCollection"]  # fmt: skip
    assert every.geoms[1].equals(shapely.Point(1.5, 0.25))
    assert every.geoms[2].equals(shapely.MultiPoint([(0, 1), (2.5, -1)]))
    assert b"MULTIPOINT ((0 1), (2.5 -1))" in wkt.out  # as it came: 0, not 0.0
    geo = invoke(["sample", "--format", "geojson", "-q", "-"], MIXED)
    assert b'{"type": "MultiPoint", "coordinates": [[0, 1], [2.5, -1]]}' in geo.out
    svg = invoke(["svg", "-q", "-"], MIXED)
    assert svg.code == 0 and svg.out.count(b"<path ") == 2  # the two lines
    assert invoke(["path", "-q", "-"], MIXED).out.count(b"\n") == 2
    strict = invoke(["sample", "--strict", "--format", "geojson", "-"], MIXED)
    assert strict.code == 2 and strict.out == b""
    assert strict.err == ["cardinal: <stdin>: $.features[1].geometry: curve 'well': a Point has "
                          "no curve (use LineString or Polygon)"]  # fmt: skip


def test_collection_members_of_several_inputs(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "a.geojson").write_text(MIXED)
    (tmp_path / "b.geojson").write_text(MIXED)
    other = json.loads(MIXED) | {"name": "other"}
    (tmp_path / "c.geojson").write_text(json.dumps(other))
    same = invoke(["sample", "--format", "geojson", "a.geojson", "b.geojson"])
    assert same.code == 0 and json.loads(same.out)["name"] == "layer"
    differ = invoke(["sample", "--format", "geojson", "a.geojson", "c.geojson"])
    assert differ.code == 0
    assert "name" not in json.loads(differ.out) and "crs" not in json.loads(differ.out)
    assert "cardinal: warning: the inputs' own collection members (crs, name) differ: none " \
           "written" in differ.err  # fmt: skip
    bad = MIXED.replace('"name": "layer"', '"name": NaN')
    (tmp_path / "d.geojson").write_text(bad)
    refused = invoke(["sample", "--format", "geojson", "-q", "d.geojson"])
    assert refused.code == 2 and refused.out == b""
    assert refused.err == ["cardinal: d.geojson: $.name: a member that is not a finite number "
                           "(NaN, Infinity, 1e999) cannot be written back as JSON"]  # fmt: skip


def test_a_fill_leaves_open_curves_unfilled():
    doc = json.dumps({"type": "FeatureCollection", "features": [
        {"type": "Feature", "properties": {"name": "road"}, "geometry": LINE},
        {"type": "Feature", "properties": {"name": "lake"},
         "geometry": {"type": "Polygon", "coordinates": RECTANGLE}}]})  # fmt: skip
    filled = invoke(["svg", "--fill", "red", "-"], doc).out.decode()
    paths = re.findall(r"<path [^>]*>", filled)
    assert len(paths) == 2
    assert 'fill="none"' in paths[0] and 'id="curve-road"' in paths[0]
    assert "fill=" not in paths[1].replace("fill-rule", "")  # the group's red
    assert 'fill="red"' in filled
    plain = invoke(["svg", "-"], doc).out.decode()
    assert 'fill="none"' not in "".join(re.findall(r"<path [^>]*>", plain))


def test_an_empty_polygon_part_and_a_left_out_outline_are_said():
    doc = json.dumps({"type": "FeatureCollection", "features": [
        {"type": "Feature", "properties": {"name": "none"},
         "geometry": {"type": "MultiPolygon", "coordinates": [[]]}},
        {"type": "Feature", "properties": {"name": "flat"},
         "geometry": {"type": "Polygon", "coordinates": [
             [[0, 0], [9, 0], [0, 0], [0, 0]], [[1, 1], [2, 1], [2, 2], [1, 1]],
             [[3, 3], [4, 3], [4, 4], [3, 3]]]}},
        {"type": "Feature", "properties": {"name": "lake"},
         "geometry": {"type": "Polygon", "coordinates": RECTANGLE}}]})  # fmt: skip
    run = invoke(["sample", "--format", "geojson", "-"], doc)
    assert run.code == 0
    assert run.err == [
        "cardinal: warning: <stdin>: $.features[0].geometry.coordinates[0]: curve 'none': a "
        "Polygon with no rings; nothing to draw (--strict makes it an error)",
        "cardinal: warning: <stdin>: $.features[1].geometry.coordinates[0]: curve 'flat' has 2 "
        "distinct points; a closed curve needs at least 3 (its 2 holes with it); left out "
        "(--strict makes it an error)",
    ]
    assert [f["properties"]["name"] for f in json.loads(run.out)["features"]] == ["lake"]


def test_a_fill_leaves_a_shape_of_open_curves_unfilled():
    rows = "shape,curve,x,y\nA,a,0,0\nA,a,1,1\nA,a,2,0\nA,b,0,3\nA,b,1,4\nA,b,2,3\n"
    open_shape = invoke(["svg", "--fill", "red", "--open", "-"], rows).out.decode()
    (path,) = re.findall(r"<path [^>]*>", open_shape)
    assert 'fill="none"' in path
    closed = invoke(["svg", "--fill", "red", "-"], rows.replace(",1,4", ",1,5")).out.decode()
    assert 'fill="none"' not in "".join(re.findall(r"<path [^>]*>", closed))


FOREIGN = json.dumps({"type": "FeatureCollection", "features": [
    {"type": "Feature", "properties": {"name": "a"},
     "geometry": {"type": "LineString", "coordinates": [[0, 0], [1, 0], [2, 1]],
                  "source": {"survey": 3}, "bbox": [0, 0, 2, 1]}},
    {"type": "Feature", "properties": {"name": "b"},
     "geometry": {"type": "GeometryCollection", "gc": [1, 2], "geometries": [
         {"type": "Polygon", "coordinates": [[[0, 0], [1, 0], [1, 1], [0, 0]]], "tag": "p"}]}},
    {"type": "Feature", "properties": {"name": "c"},
     "geometry": {"type": "GeometryCollection", "geometries": []}},
]})  # fmt: skip


def test_a_geometrys_foreign_members_are_written_back_and_an_empty_collection_is_said():
    """RFC 7946 (section 6.1) allows foreign members on geometries too: GeoJSON output keeps
    them (not bbox, which smoothing changes), at every depth; an empty GeometryCollection in
    a collection is written back empty, with the warning the other empty geometries get."""
    run = invoke(["sample", "--format", "geojson", "--per-segment", "2", "-"], FOREIGN)
    assert run.code == 0, run.err
    assert run.err == [
        "cardinal: warning: <stdin>: $.features[2].geometry: curve 'c': a GeometryCollection "
        "with no geometries; nothing to draw (--strict makes it an error)"
    ]
    a, b, c = (f["geometry"] for f in json.loads(run.out)["features"])
    assert a["source"] == {"survey": 3} and "bbox" not in a
    assert shapely.geometry.shape(a).is_valid and len(a["coordinates"]) == 5
    assert b["gc"] == [1, 2] and b["geometries"][0]["tag"] == "p"
    assert shapely.geometry.shape(b).geoms[0].geom_type == "Polygon"
    assert c == {"type": "GeometryCollection", "geometries": []}
    bad = FOREIGN.replace('"tag": "p"', '"tag": NaN')
    run = invoke(["sample", "-q", "--format", "geojson", "-"], bad)
    assert run.code == 2 and run.err == [
        "cardinal: <stdin>: $.features[1].geometry.geometries[0].tag: a member that is not a "
        "finite number (NaN, Infinity, 1e999) cannot be written back as JSON"
    ]


# the tip of a narrow estuary (a hairpin of the UK's outline in Natural Earth's 1:50m
# countries): at the default 3 decimals of its size its smoothed ring wrote one vertex twice
ESTUARY = json.dumps({"type": "Polygon", "coordinates": [[
    [-4.8258, 55.92945], [-4.80785, 55.93987], [-4.58465, 55.93813], [-4.67105, 55.96764],
    [-4.84385, 56.05097], [-4.5, 59], [-13, 59], [-13, 53], [-4.8258, 55.92945]]]})  # fmt: skip


@pytest.mark.parametrize("fmt", ["geojson", "wkt", "csv"])
def test_rounding_does_not_spoil_a_ring_whose_curve_is_simple(fmt):
    assert "  simple              yes" in invoke(["check", "-"], ESTUARY).text
    run = invoke(["sample", "--format", fmt, "-"], ESTUARY)
    assert run.code == 0 and run.err == []
    if fmt == "geojson":
        ring = shapely.geometry.shape(json.loads(run.out)["features"][0]["geometry"])
    elif fmt == "wkt":
        ring = shapely.wkt.loads(run.text)
    else:
        rows = [line.split(",") for line in run.text.splitlines()[1:]]
        ring = shapely.Polygon([(float(r[-2]), float(r[-1])) for r in rows])
    assert ring.is_valid, shapely.is_valid_reason(ring)
    coords = ring.exterior.coords[:-1]
    assert len(set(coords)) == len(coords)  # no vertex written twice


def test_an_explicit_precision_that_spoils_a_ring_is_kept_and_said():
    run = invoke(["sample", "--format", "geojson", "--precision", "3", "-"], ESTUARY)
    assert run.code == 0
    ring = shapely.geometry.shape(json.loads(run.out)["features"][0]["geometry"])
    assert not ring.is_valid  # the decimals asked for
    assert run.err == [
        "cardinal: warning: rounding to --precision 3 makes 1 ring touch or cross itself "
        "(curve 'stdin'); more decimals keep it simple"
    ]


def test_a_polygon_is_named_as_its_ring_when_a_curve_before_it_is_left_out():
    triangle = [[[60, 0], [70, 0], [65, 8], [60, 0]]]
    members = [{"type": "Point", "coordinates": [1, 2]},
               {"type": "LineString", "coordinates": [[20, 20], [25, 25], [30, 20]]},
               {"type": "Polygon", "coordinates": triangle}]  # fmt: skip
    feature = {"type": "Feature", "properties": {"name": "gc"},
               "geometry": {"type": "GeometryCollection", "geometries": members}}  # fmt: skip
    run = invoke(["check", "-q", "--format", "json", "-"], json.dumps(feature))
    assert run.code == 0
    named = [(c["name"], c.get("polygon"), c.get("ring")) for c in json.loads(run.out)["curves"]]
    # the point left out keeps its name, gc; the polygon is its ring's, not the point's
    assert named == [("gc-2", None, None), ("gc-3", "gc-3", "exterior")]
