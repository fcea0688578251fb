"""``cardinal sample``: the three samplings, the four formats, the extra columns.

Expected points, arc lengths and curvatures come from the independent
reference segments (``paper_reference``) evaluated here with Bernstein sums,
Gauss-Legendre quadrature and the curvature formula ``(x'y'' - y'x'') /
|r'|^3``; formats are read back with Python's ``csv`` and ``json``.
"""

from __future__ import annotations

import csv
import io
import json
import re

import numpy as np
import paper_reference as R
import pytest
from conftest import SAMPLE_NAMES, SAMPLES, bezier_points, invoke, sample_curves
from hypothesis import given, settings
from hypothesis import strategies as st


def reference(name: str) -> list[tuple[np.ndarray, bool]]:
    out = []
    for points, closed in sample_curves(name):
        segments, _ = R.natural_segments(R.fractions(points), closed)
        out.append((np.array(R.as_floats(segments)), closed))
    return out


def rows(text: str) -> list[dict[str, str]]:
    return list(csv.DictReader(io.StringIO(text)))


def xy(table: list[dict[str, str]]) -> np.ndarray:
    return np.array([[float(r["x"]), float(r["y"])] for r in table])


def derivatives(segments: np.ndarray, index: np.ndarray, s: np.ndarray) -> tuple:
    p = segments[index]
    u = 1.0 - s[:, None]
    s2 = s[:, None]
    d1 = 3 * (u * u * (p[:, 1] - p[:, 0]) + 2 * u * s2 * (p[:, 2] - p[:, 1]))
    d1 += 3 * s2 * s2 * (p[:, 3] - p[:, 2])
    d2 = 6 * (u * (p[:, 2] - 2 * p[:, 1] + p[:, 0]) + s2 * (p[:, 3] - 2 * p[:, 2] + p[:, 1]))
    return d1, d2


def arc_to(segments: np.ndarray, index: np.ndarray, s: np.ndarray) -> np.ndarray:
    """Arc length from the start to (index, s): whole segments, then a partial one (Gauss)."""
    x, w = np.polynomial.legendre.leggauss(48)
    lengths = []
    for i, t in zip(index.tolist(), s.tolist(), strict=True):
        total = 0.0
        for j, top in [(j, 1.0) for j in range(i)] + [(i, t)]:
            nodes = (x + 1) * top / 2
            d1, _ = derivatives(segments, np.full(len(nodes), j), nodes)
            total += float(np.hypot(*d1.T) @ w) * top / 2
        lengths.append(total)
    return np.array(lengths)


# ----------------------------------------------------------------------------- per segment


@pytest.mark.parametrize("name", SAMPLE_NAMES)
def test_default_is_16_per_segment_on_the_curve(cli, name):
    run = cli("sample", "-q", "--precision", "12", str(SAMPLES / name))
    assert (run.code, run.err) == (0, [])
    table = rows(run.text)
    curves = reference(name)
    several = len(curves) > 1
    shapes = {"glyph-B.csv", "ring.geojson", "iceland.geojson", "italy.geojson"}
    header = (["shape"] if name in shapes else []) + (["curve"] if several else []) + ["x", "y"]
    assert list(table[0]) == header  # rings of a shape say so: they read back as one
    names = [r["curve"] for r in table] if several else [""] * len(table)
    blocks = [names.index(n) for n in dict.fromkeys(names)] + [len(table)]
    assert len(blocks) - 1 == len(curves)
    s = np.arange(16) / 16
    for (segments, closed), a, b in zip(curves, blocks[:-1], blocks[1:], strict=True):
        got = xy(table[a:b])
        want = np.concatenate([bezier_points(segments, s).reshape(-1, 2), segments[-1:, 3]])
        assert len(got) == 16 * len(segments) + 1
        np.testing.assert_allclose(got, want, atol=1e-11 * max(1.0, np.abs(want).max()))
        if closed:
            assert table[b - 1]["x"] == table[a]["x"] and table[b - 1]["y"] == table[a]["y"]


def test_per_segment_and_columns(cli):
    run = cli("sample", "--per-segment", "4", "--columns", "segment,s,curvature",
              "--precision", "12", str(SAMPLES / "zigzag.csv"))  # fmt: skip
    table = rows(run.text)
    assert list(table[0]) == ["x", "y", "segment", "s", "curvature"]
    ((segments, _),) = reference("zigzag.csv")
    k = len(segments)
    segment = np.array([int(r["segment"]) for r in table])
    s = np.array([float(r["s"]) for r in table])
    np.testing.assert_array_equal(segment, [*np.repeat(np.arange(k), 4), k - 1])
    np.testing.assert_array_equal(s, [*np.tile([0, 0.25, 0.5, 0.75], k), 1.0])
    d1, d2 = derivatives(segments, segment, s)
    curvature = (d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0]) / np.hypot(*d1.T) ** 3
    got = np.array([float(r["curvature"]) for r in table])
    np.testing.assert_allclose(got, curvature, rtol=1e-9, atol=1e-9)
    # y up: the first parabola, Q(0.5, 2) from (0, 0), turns clockwise: r' x r'' = -4 < 0
    assert got[0] == pytest.approx(-4 / np.hypot(1, 4) ** 3, rel=1e-9)


def test_sample_never_negates_y(cli):
    up = rows(cli("sample", "--per-segment", "2", str(SAMPLES / "hexagon.csv")).text)
    down = rows(cli("sample", "--per-segment", "2", "--y-down", str(SAMPLES / "hexagon.csv")).text)
    assert up == down
    assert [float(up[2]["x"]), float(up[2]["y"])] == [4.0, 0.0]
    assert [float(up[4]["x"]), float(up[4]["y"])] == [6.0, 1.5]


@pytest.mark.parametrize("precision", ["0", "2", "5"])
def test_precision(cli, precision):
    run = cli("sample", "--precision", precision, str(SAMPLES / "wave.txt"))
    ((segments, _),) = reference("wave.txt")
    got = xy(rows(run.text))
    for token in re.split(r"[,\n]", run.text.split("\n", 1)[1]):
        assert len(token.partition(".")[2]) <= int(precision)
    s = np.arange(16) / 16
    want = np.concatenate([bezier_points(segments, s).reshape(-1, 2), segments[-1:, 3]])

    # rounded as Python rounds, then a point whose text repeats the one before is left out
    def shown(v: float) -> str:  # fixed point, no "-0"
        return (
            f"{v:.{precision}f}".lstrip("-")
            if float(f"{v:.{precision}f}") == 0
            else f"{v:.{precision}f}"
        )

    text = [(shown(x), shown(y)) for x, y in want]
    kept = [j for j in range(len(text)) if j == 0 or text[j] != text[j - 1]]
    assert len(got) == len(kept) and (precision != "0" or len(kept) < len(want))
    assert np.abs(got - want[kept]).max() <= 0.5 * 10.0 ** -int(precision) + 1e-12


# ----------------------------------------------------------------------------- spacing, tolerance


@pytest.mark.parametrize("spacing", ["0.75", "2"])
def test_spacing_gives_equal_arc_lengths(cli, spacing):
    run = cli("sample", "--spacing", spacing, "--columns", "segment,s", "--precision", "12",
              str(SAMPLES / "spiral.tsv"))  # fmt: skip
    table = rows(run.text)
    ((segments, _),) = reference("spiral.tsv")
    index = np.array([int(r["segment"]) for r in table])
    s = np.array([float(r["s"]) for r in table])
    arcs = arc_to(segments, index, s)
    total = arc_to(segments, np.array([len(segments) - 1]), np.array([1.0]))[0]
    d = float(spacing)
    n = int(total // d)
    np.testing.assert_allclose(arcs[:-1], d * np.arange(len(arcs) - 1), atol=1e-7 * total)
    assert len(arcs) - 1 in (n, n + 1)  # the end is added unless it falls on a multiple
    assert arcs[-1] == pytest.approx(total, rel=1e-12)
    # and the points are those of the curve at (segment, s)
    want = np.array([bezier_points(segments[i : i + 1], np.array([t]))[0, 0]
                     for i, t in zip(index, s, strict=True)])  # fmt: skip
    np.testing.assert_allclose(xy(table), want, atol=1e-11)


@pytest.mark.parametrize("tolerance", ["0.1", "0.003"])
def test_tolerance_keeps_every_chord_within_e_of_the_curve(cli, tolerance):
    run = cli("sample", "--tolerance", tolerance, "--columns", "segment,s", "--precision", "12",
              str(SAMPLES / "hexagon.csv"))  # fmt: skip
    table = rows(run.text)
    ((segments, _),) = reference("hexagon.csv")
    index = np.array([int(r["segment"]) for r in table])
    s = np.array([float(r["s"]) for r in table])
    p = xy(table)
    e = float(tolerance)
    worst = 0.0
    for j in range(len(table) - 1):
        i0, s0, i1, s1 = index[j], s[j], index[j + 1], s[j + 1]
        if i1 != i0:  # the chord ends at the next segment's start
            assert (i1, s1) == (i0 + 1, 0.0)
            s1 = 1.0
        assert s1 > s0
        between = bezier_points(segments[i0 : i0 + 1], np.linspace(s0, s1, 65))[0]
        a, b = p[j], p[j + 1]
        u = b - a
        t = np.clip((between - a) @ u / (u @ u), 0, 1)
        worst = max(worst, float(np.hypot(*(between - a - t[:, None] * u).T).max()))
    assert worst <= e * (1 + 1e-6)
    assert worst >= e / 8  # not absurdly dense either
    assert xy(table)[-1].tolist() == xy(table)[0].tolist()  # closed: ends at the first point


def dense_curve(segments: np.ndarray, per_segment: int = 20001) -> np.ndarray:
    return bezier_points(segments, np.linspace(0, 1, per_segment)).reshape(-1, 2)


@pytest.mark.parametrize("name", ["hexagon.csv", "wave.txt", "spiral.tsv"])
@pytest.mark.parametrize("tolerance", ["0.01", "1e-4", "1e-6"])
def test_tolerance_holds_for_the_written_polyline_at_the_default_precision(cli, name, tolerance):
    """Rounding included: the text is within E of the curve, both ways, with no repeats."""
    import shapely

    run = cli("sample", "--tolerance", tolerance, str(SAMPLES / name))
    assert (run.code, run.err) == (0, [])
    got = xy(rows(run.text))
    ((segments, _),) = reference(name)
    e = float(tolerance)
    curve = shapely.LineString(dense_curve(segments))
    written = shapely.LineString(got)
    # every written point is the curve's, moved by rounding at most E / 10
    assert shapely.distance(curve, shapely.points(got)).max() <= e / 10
    # and the curve never strays more than E from the written polyline
    assert shapely.distance(written, shapely.points(dense_curve(segments, 401))).max() <= e
    assert not (got[1:] == got[:-1]).all(axis=1).any()


@pytest.mark.parametrize("spacing", ["0.5", "0.001"])
def test_spacing_rounds_within_a_thousandth_of_the_spacing(cli, spacing):
    import shapely

    run = cli("sample", "--spacing", spacing, str(SAMPLES / "wave.txt"))
    got = xy(rows(run.text))
    ((segments, _),) = reference("wave.txt")
    curve = shapely.LineString(dense_curve(segments))
    assert shapely.distance(curve, shapely.points(got)).max() <= float(spacing) / 1000


FORMATS = ["csv", "json", "geojson", "wkt"]


def polylines(text: str, fmt: str) -> list[np.ndarray]:
    """Every written polyline (a Polygon's exterior ring) of a ``sample`` output."""
    import shapely.wkt

    if fmt == "csv":
        table = rows(text)
        names = [r.get("curve", "") for r in table]
        return [xy([r for r, n in zip(table, names, strict=True) if n == k]) for k in set(names)]
    if fmt == "json":
        return [np.array(c["points"], float) for c in json.loads(text)]
    if fmt == "geojson":
        geometries = [f["geometry"] for f in json.loads(text)["features"]]
        return [np.array(g["coordinates"][0] if g["type"] == "Polygon" else g["coordinates"],
                         float) for g in geometries]  # fmt: skip
    whole = shapely.wkt.loads(text)  # one WKT: a geometry, or a collection of them
    shapes = (
        list(getattr(whole, "geoms", [whole]))
        if whole.geom_type == "GeometryCollection"
        else [whole]
    )
    return [np.array(getattr(g, "exterior", g).coords) for g in shapes]


@pytest.mark.parametrize("fmt", FORMATS)
@pytest.mark.parametrize(
    "options",
    [
        ["--per-segment", "2000"],
        ["--precision", "0"],
        ["--spacing", "1e-3", "--precision", "2", "-q"],
    ],
)
def test_no_written_polyline_repeats_a_vertex(cli, fmt, options):
    """Rounding makes neighbours equal here; each is written once, and rings stay closed."""
    run = cli("sample", *options, "--format", fmt, str(SAMPLES / "several.csv"))
    assert (run.code, run.err) == (0, [])
    lines = polylines(run.text, fmt)
    assert len(lines) == 2
    for line in lines:
        assert len(line) >= 3 and not (line[1:] == line[:-1]).all(axis=1).any()


@pytest.mark.parametrize("fmt", ["geojson", "wkt"])
def test_iceland_at_a_fine_tolerance_is_a_valid_polygon(cli, fmt):
    """The report's case: the default precision used to print 3 decimals, making a bow tie."""
    import shapely
    import shapely.wkt

    run = cli("sample", str(SAMPLES / "iceland.geojson"), "--tolerance", "1.09e-5", "--format", fmt)
    assert (run.code, run.err) == (0, [])
    if fmt == "wkt":
        whole = shapely.wkt.loads(run.text)
        shapes = list(whole.geoms) if whole.geom_type == "GeometryCollection" else [whole]
    else:
        shapes = [shapely.geometry.shape(f["geometry"]) for f in json.loads(run.text)["features"]]
    assert shapes and all(shapely.is_valid(g) for g in shapes), [
        shapely.is_valid_reason(g) for g in shapes
    ]


def test_an_explicit_precision_keeps_the_tolerance_while_it_can(cli):
    """Flattened within E - r: at 3 decimals the written polyline is still within 0.01."""
    import shapely

    run = cli("sample", str(SAMPLES / "hexagon.csv"), "--tolerance", "0.01", "--precision", "3")
    assert (run.code, run.err) == (0, [])
    ((segments, _),) = reference("hexagon.csv")
    written = shapely.LineString(xy(rows(run.text)))
    assert shapely.distance(written, shapely.points(dense_curve(segments, 401))).max() <= 0.01


def test_an_explicit_precision_too_coarse_for_the_tolerance_warns(cli):
    source = str(SAMPLES / "hexagon.csv")
    options = ["--tolerance", "0.01", "--precision", "2"]
    run = cli("sample", source, *options)
    assert run.code == 0 and run.err == [
        "cardinal: warning: --precision 2 moves points by up to 0.00707, more than half of "
        "--tolerance 0.01: the written polyline may be 0.0121 from the curve"
    ]
    quiet = cli("sample", source, *options, "-q")
    assert (quiet.err, quiet.out) == ([], run.out)


def test_a_small_curve_beside_a_large_one_gets_the_decimals_it_needs(cli):
    """At the input's default precision (0 decimals here) the islet would be one point."""
    text = (
        "curve,x,y\nbig,0,0\nbig,10000,0\nbig,10000,10000\nbig,0,10000\n"
        "islet,5000,5000\nislet,5000.3,5000\nislet,5000.1,5000.3\n"
    )
    run = cli("sample", "--per-segment", "4", "--closed", stdin=text)
    assert (run.code, run.err) == (0, [])
    table = rows(run.text)
    big = [r for r in table if r["curve"] == "big"]
    islet = [r for r in table if r["curve"] == "islet"]
    assert all("." not in r["x"] + r["y"] for r in big)  # the input's precision
    points = [(r["x"], r["y"]) for r in islet]
    assert len(points) >= 4 and points[0] == points[-1] and len(set(points)) == len(points) - 1
    assert all(a != b for a, b in zip(points, points[1:], strict=False))
    assert any("." in x + y for x, y in points)  # more decimals than the big square's
    fixed = cli("sample", "--per-segment", "4", "--closed", "--precision", "0", stdin=text)
    assert fixed.code == 2 and "curve 'islet': only" in fixed.err[0]


@pytest.mark.parametrize("precision", ["14", "17"])
def test_curvature_at_the_finest_precisions(cli, precision):
    """The curvature column has 4 more decimals than x and y, but never more than 17."""
    run = cli(
        "sample", "--precision", precision, "--columns", "curvature", str(SAMPLES / "hexagon.csv")
    )
    assert (run.code, run.err) == (0, [])
    assert max(len(r["curvature"].partition(".")[2]) for r in rows(run.text)) <= 17


def test_columns_given_twice_is_a_usage_error(cli):
    run = cli("sample", "--columns", "s,segment,s", str(SAMPLES / "hexagon.csv"))
    assert (run.code, run.out, run.err) == (2, b"", ["cardinal: --columns: 's' given twice"])


def test_a_precision_too_coarse_for_a_curve_is_one_line(cli, tmp_path):
    target = tmp_path / "out.csv"
    run = cli("sample", "--precision", "0", "-o", str(target), stdin="0,0\n0.2,0.1\n0.3,0\n")
    assert (run.code, run.out) == (2, b"")
    assert run.err == [
        "cardinal: <stdin>:1: curve 'stdin': only 1 distinct point at 0 decimals; raise --precision"
    ]
    assert not target.exists()


# ----------------------------------------------------------------------------- formats


def test_wkt(cli):
    import shapely.wkt

    # several curves: one GEOMETRYCOLLECTION, a member a line (a WKT reader takes it whole)
    run = cli("sample", "--per-segment", "1", "--format", "wkt", str(SAMPLES / "several.csv"))
    assert run.text.splitlines() == [
        "GEOMETRYCOLLECTION (",
        "POLYGON ((0 0, 3 0, 1.5 2.5, 0 0)),",
        "LINESTRING (5 0, 6 1.5, 8 2, 10 1.5, 11 0)",
        ")",
    ]
    whole = shapely.wkt.loads(run.text)
    assert [g.geom_type for g in whole.geoms] == ["Polygon", "LineString"]
    assert whole.geoms[0].area == 3.75  # by hand: base 3, height 2.5
    # one curve: its geometry alone
    one = cli("sample", "--per-segment", "1", "--format", "wkt", str(SAMPLES / "hexagon.csv"))
    assert one.text.startswith("POLYGON ((") and one.text.count("\n") == 1
    assert shapely.wkt.loads(one.text).geom_type == "Polygon"


def test_json(cli):
    run = cli("sample", "--per-segment", "1", "--format", "json", "--columns", "segment,s",
              str(SAMPLES / "several.csv"))  # fmt: skip
    doc = json.loads(run.text)
    assert doc == [
        {
            "name": "triangle",
            "closed": True,
            "points": [[0, 0], [3, 0], [1.5, 2.5], [0, 0]],
            "segment": [0, 1, 2, 2],
            "s": [0, 0, 0, 1],
        },
        {
            "name": "arc",
            "closed": False,
            "points": [[5, 0], [6, 1.5], [8, 2], [10, 1.5], [11, 0]],
            "segment": [0, 1, 2, 3, 3],
            "s": [0, 0, 0, 0, 1],
        },
    ]


def test_geojson(cli):
    run = cli("sample", "--per-segment", "1", "--format", "geojson", str(SAMPLES / "several.csv"))
    doc = json.loads(run.text)
    assert doc["type"] == "FeatureCollection"
    triangle, arc = doc["features"]
    assert triangle["properties"] == {"name": "triangle"}
    assert triangle["geometry"] == {
        "type": "Polygon",
        "coordinates": [[[0, 0], [3, 0], [1.5, 2.5], [0, 0]]],
    }
    assert arc["geometry"] == {
        "type": "LineString",
        "coordinates": [[5, 0], [6, 1.5], [8, 2], [10, 1.5], [11, 0]],
    }


def test_csv_names_are_quoted(cli):
    doc = [{"name": 'a, "b"', "points": [[0, 0], [1, 1]]}, {"points": [[2, 2], [3, 3]]}]
    run = cli("sample", "--per-segment", "1", stdin=json.dumps(doc))
    assert rows(run.text) == [
        {"curve": 'a, "b"', "x": "0", "y": "0"},
        {"curve": 'a, "b"', "x": "1", "y": "1"},
        {"curve": "stdin", "x": "2", "y": "2"},
        {"curve": "stdin", "x": "3", "y": "3"},
    ]


def test_several_inputs_one_output(cli):
    hexagon, wave = str(SAMPLES / "hexagon.csv"), str(SAMPLES / "wave.txt")
    run = cli("sample", "--per-segment", "2", hexagon, wave)
    table = rows(run.text)
    assert [r["curve"] for r in table] == ["hexagon"] * 13 + ["wave"] * 13
    alone = rows(cli("sample", "--per-segment", "2", hexagon).text)
    assert [{"x": r["x"], "y": r["y"]} for r in table[:13]] == alone


# ----------------------------------------------------------------------------- usage


@pytest.mark.parametrize(
    ("options", "message"),
    [
        (
            ["--per-segment", "4", "--spacing", "1"],
            "cardinal: choose one of --per-segment, --spacing and --tolerance",
        ),
        (
            ["--spacing", "1", "--tolerance", "0.1"],
            "cardinal: choose one of --per-segment, --spacing and --tolerance",
        ),
        (
            ["--columns", "segment,speed"],
            "cardinal: --columns: unknown column 'speed' (use segment, s, curvature)",
        ),
        (
            ["--columns", "s", "--format", "wkt"],
            "cardinal: --columns cannot be used with --format wkt",
        ),
    ],
)
def test_usage_problems(cli, tmp_path, options, message):
    target = tmp_path / "out.csv"
    run = cli("sample", str(SAMPLES / "hexagon.csv"), *options, "-o", str(target))
    assert (run.code, run.out, run.err) == (2, b"", [message])
    assert not target.exists()


@pytest.mark.parametrize(
    ("options", "option"),
    [
        (["--per-segment", "0"], "--per-segment"),
        (["--per-segment", "2.5"], "--per-segment"),
        (["--spacing", "0"], "--spacing"),
        (["--tolerance", "-1"], "--tolerance"),
        (["--format", "svg"], "--format"),
    ],
)
def test_out_of_range_values_are_one_line_usage_errors(cli, options, option):
    run = cli("sample", str(SAMPLES / "hexagon.csv"), *options)
    assert run.code == 2 and run.out == b"" and len(run.err) == 1
    assert run.err[0].startswith(f"cardinal: {option}: ")
    assert run.err[0].endswith("(see cardinal sample --help)")


@pytest.mark.parametrize(
    "options",
    [
        ["--tension", "3"],
        ["--bias", "none", "--tangents", "centripetal"],
        ["--bias", "manual", "--bias-value", "0.4", "--tangents", "chordal"],
        ["--closed", "--tangents", "bisector"],
        ["--ends", "paper"],
    ],
)
def test_curve_options_reach_sample_as_they_reach_path(cli, options):
    from conftest import parse_path

    source = str(SAMPLES / "spiral.tsv")
    d = cli("path", source, "--y-down", "--precision", "12", *options).text.strip()
    segments, _, _ = parse_path(d)
    got = xy(rows(cli("sample", source, "--per-segment", "3", "--precision", "12", *options).text))
    s = np.arange(3) / 3
    want = np.concatenate([bezier_points(segments, s).reshape(-1, 2), segments[-1:, 3]])
    np.testing.assert_allclose(got, want, atol=1e-10)


@pytest.mark.parametrize("options", [["--spacing", "1e-9"], ["--tolerance", "1e-300"]])
def test_too_many_points_is_one_line_naming_the_file_and_curve(cli, tmp_path, options):
    source = str(SAMPLES / "hexagon.csv")
    target = tmp_path / "out.csv"
    run = cli("sample", source, *options, "-o", str(target))
    assert (run.code, run.out) == (2, b"")
    assert len(run.err) == 1 and "more than the limit" in run.err[0]
    assert not target.exists()
    assert run.err[0].startswith(f"cardinal: {source}:3: curve 'hexagon': ")


@settings(max_examples=60, deadline=None)
@given(
    st.lists(
        st.tuples(st.integers(-500, 500), st.integers(-500, 500)),
        min_size=3,
        max_size=9,
        unique=True,
    ),
    st.booleans(),
    st.integers(1, 5),
)
def test_every_point_is_interpolated_and_a_closed_polyline_returns(coords, closed, n):
    p = np.array(coords, dtype=np.float64) / 8  # exact binary fractions
    text = "".join(f"{x!r},{y!r}\n" for x, y in p.tolist())
    flag = "--closed" if closed else "--open"
    run = invoke(["sample", flag, "--per-segment", str(n), "--precision", "17"], text)
    assert run.code == 0, run.err
    got = xy(rows(run.text))
    k = len(p) if closed else len(p) - 1
    assert len(got) == k * n + 1
    want = np.vstack([p, p[:1]]) if closed else p
    np.testing.assert_allclose(got[::n], want, atol=1e-12 * 64)


# ----------------------------------------------------------------------------- streaming


def request(columns: str, fmt: str):
    """What ``sample --format FMT --columns COLUMNS`` asks (the rest as by default)."""
    from cli.requests import CurveOptions, SampleRequest

    return SampleRequest(curve=CurveOptions(), output="-", quiet=True, per_segment=None,
                         spacing=None, tolerance=None, fmt=fmt, columns=columns)  # fmt: skip


def built(*names: str):
    from cli.pipeline import each_input
    from cli.requests import CurveOptions

    errors: list[str] = []
    good = [
        item
        for _, b in each_input([str(SAMPLES / n) for n in names], CurveOptions(), errors)
        for item in b
    ]
    assert not errors
    return [(item, 4) for item in good]


@pytest.mark.parametrize(
    ("fmt", "columns"),
    [
        ("csv", ""),
        ("csv", "segment,s,curvature"),
        ("wkt", ""),
        ("json", "s,curvature"),
        ("geojson", "segment"),
    ],
)
def test_streamed_pieces_are_the_whole_output(cli, monkeypatch, fmt, columns):
    from cli.numtext import formatter
    from cli.write.polylines import sample_bytes, sample_chunks

    named = built("hexagon.csv", "wave.txt")
    opts = request(columns, fmt)
    whole = sample_bytes(named, ("per_segment", 5), opts)
    monkeypatch.setattr(formatter, "BLOCK", 12)  # a few rows per block: many pieces
    pieces = list(sample_chunks(named, ("per_segment", 5), opts))
    assert len(pieces) > 10
    assert b"".join(pieces) == whole
    args = ["sample", "--per-segment", "5", "--precision", "4", "--format", fmt]
    run = cli(*args, *(["--columns", columns] if columns else []), str(SAMPLES / "hexagon.csv"),
              str(SAMPLES / "wave.txt"))  # fmt: skip
    assert run.text.encode() == whole


def test_a_stream_failing_midway_leaves_the_old_file(tmp_path):
    from cli.output import write_output
    from cli.write.polylines import sample_bytes, sample_chunks

    named = built("hexagon.csv")
    opts = request("s", "csv")
    target = tmp_path / "out.csv"
    target.write_bytes(b"old\n")

    def failing():
        pieces = sample_chunks(named, ("per_segment", 50), opts)
        yield next(pieces)
        yield next(pieces)
        raise RuntimeError("disk on fire")

    with pytest.raises(RuntimeError, match="disk on fire"):
        write_output(str(target), failing())
    assert target.read_bytes() == b"old\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out.csv"]  # no partial file left
    write_output(str(target), sample_chunks(named, ("per_segment", 50), opts))
    assert target.read_bytes() == sample_bytes(named, ("per_segment", 50), opts)


def test_refusals_come_before_the_first_piece(monkeypatch):
    # every polyline is made when the pieces are asked for, before any is formatted
    import spline.sample
    from cli.read.model import InputError
    from cli.write.polylines import sample_chunks
    from spline import SplineError

    named = built("hexagon.csv", "wave.txt")
    made = []

    def second_refuses(segments, n):
        made.append(n)
        if len(made) == 2:
            raise SplineError("too many points")
        return per_segment(segments, n)

    def the_set_refuses(segments, offsets, n):
        raise SplineError("a set the door refuses: each curve is sampled alone")

    per_segment = spline.sample.per_segment
    monkeypatch.setattr(spline.sample, "per_segment", second_refuses)
    monkeypatch.setattr(spline.sample, "per_segment_set", the_set_refuses)
    with pytest.raises(InputError, match="wave.*too many points"):
        sample_chunks(named, ("per_segment", 5), request("", "csv"))


@pytest.mark.parametrize("fmt", ["geojson", "wkt"])
def test_curves_of_two_precisions_mixed_are_written_as_one_at_a_time(fmt, monkeypatch):
    """cli.write.polylines.Tables formats many small tables in windows of one precision: a
    collection whose tiny curves get more decimals than its large ones (mixed, with rings
    written backwards) comes out as each table formatted alone (a window of at most one row
    streams every table alone)."""
    import cli.write.polylines as polylines

    rng = np.random.default_rng(5)
    features = []
    for j in range(60):
        scale = 1e-3 if j % 3 == 1 else 100.0
        p = (rng.normal(size=(int(rng.integers(3, 9)), 2)).cumsum(axis=0) * scale).round(6)
        if j % 4 == 3:  # a ring: closed, and wound as RFC 7946 says
            geometry = {"type": "Polygon", "coordinates": [[*p.tolist(), p[0].tolist()]]}
        else:
            geometry = {"type": "LineString", "coordinates": p.tolist()}
        features.append({"type": "Feature", "properties": {"k": j}, "geometry": geometry})
    doc = json.dumps({"type": "FeatureCollection", "features": features})
    args = ["sample", "--format", fmt, "--per-segment", "3", "-"]
    texts = []
    for window in (1, 7, 40, 1 << 16):
        monkeypatch.setattr(polylines, "_WINDOW", window)
        run = invoke(args, doc)
        assert run.code == 0, run.err
        texts.append(run.out)
    assert len(set(texts)) == 1
    digits = {len(x.split(b".")[1]) for x in re.findall(rb"-?\d+\.\d+", texts[0])}
    assert len(digits) > 1  # two precisions at least, or the test tests nothing


def test_a_ring_too_short_for_the_spacing_is_written_through_its_own_points():
    """A unit octagon (perimeter about 6.1) at --spacing 7 or 4 has too few points at that
    spacing for a ring (3 and the closing one): it is written through its 8 points, with
    one warning; at --spacing 3 it has 3 (a triangle), and no warning."""
    import shapely.geometry

    a = 2 * np.pi * np.arange(9) / 8
    ring = np.column_stack([np.cos(a), np.sin(a)]).round(12).tolist()
    doc = json.dumps({"type": "Polygon", "coordinates": [ring]})
    for spacing, count, warned in (("7", 9, True), ("4", 9, True), ("3", 4, False)):
        run = invoke(["sample", "--spacing", spacing, "--format", "geojson", "-"], doc)
        assert run.code == 0, run.err
        shape = shapely.geometry.shape(json.loads(run.out)["features"][0]["geometry"])
        assert shape.is_valid and len(shape.exterior.coords) == count
        want = [f"cardinal: warning: <stdin>: curve 'stdin': --spacing {spacing} leaves it "
                f"{2 if spacing == '7' else 3} points; written through its 8 points"]  # fmt: skip
        assert run.err == (want if warned else [])
        if warned:
            assert invoke(["sample", "-q", "--spacing", spacing, "-"], doc).err == []


def test_a_run_that_fails_says_one_line_not_its_warnings_too():
    """The octagon's --spacing warning waits until every curve is written: when a tiny
    line is then refused (one distinct point at the --precision given), stderr holds the
    refusal alone."""
    a = 2 * np.pi * np.arange(9) / 8
    ring = np.column_stack([np.cos(a), np.sin(a)]).round(12).tolist()
    features = [
        {"type": "Feature", "properties": {"name": "ring"},
         "geometry": {"type": "Polygon", "coordinates": [ring]}},
        {"type": "Feature", "properties": {"name": "tiny"},
         "geometry": {"type": "LineString", "coordinates": [[0, 0], [0.01, 0.01]]}},
    ]  # fmt: skip
    doc = json.dumps({"type": "FeatureCollection", "features": features})
    run = invoke(["sample", "--spacing", "7", "--precision", "1", "-"], doc)
    assert run.code == 2 and run.out == b""
    assert len(run.err) == 1 and "curve 'tiny'" in run.err[0], run.err
    run = invoke(["sample", "--spacing", "7", "--precision", "3", "-"], doc)
    assert run.code == 0 and len(run.err) == 1 and "curve 'ring'" in run.err[0], run.err
