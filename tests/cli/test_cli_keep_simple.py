"""``--keep-simple`` on the command line: check's ``relaxed`` report, the warning, every command.

Expected values: the thin C whose tips cross at tension 2 and are relieved in
two rounds to ``2 * 0.7^2 = 0.98`` at input points 0, 3, 4, 7 (by hand: the
tips are the points next to the C's opening); path data parsed back with the
test-only SVG parser of ``conftest``.
"""

from __future__ import annotations

import json

import numpy as np
import pytest
from conftest import SAMPLES, invoke, parse_path

THIN_C = [[1, 0.1], [-0.53, 0.85], [-0.53, -0.85], [1, -0.1],
          [0.7, -0.07], [-0.37, -0.59], [-0.37, 0.59], [0.7, 0.07]]  # fmt: skip
BOWTIE = [[0, 0], [2, 2], [2, 0], [0, 2]]
WARNING = (
    "cardinal: warning: {}: curve {!r}: the input polygon is not simple; --keep-simple does nothing"
)
REAL = ["greece.json", "iceland.geojson", "italy.geojson", "glyph-B.csv", "glyph-S.csv"]


def csv_file(tmp_path, name, points, closed=True):
    rows = [*points, points[0]] if closed else points
    path = tmp_path / f"{name}.csv"
    path.write_text("x,y\n" + "".join(f"{x},{y}\n" for x, y in rows))
    return str(path)


def test_check_relaxed_json(tmp_path):
    src = csv_file(tmp_path, "c", THIN_C)
    # the thin C needs two rounds on the paper's unbounded curve (the bound itself
    # takes the tips half way: one round there)
    run = invoke(["check", src, "--format", "json", "--keep-simple", "--require", "simple",
                  "--bound", "none"])  # fmt: skip
    assert run.code == 0, run.err
    (curve,) = json.loads(run.text)["curves"]
    assert curve["simple"] is True
    assert [r["point"] for r in curve["relaxed"]] == [0, 3, 4, 7]
    assert [r["tension"] for r in curve["relaxed"]] == pytest.approx([0.98] * 4, rel=1e-14)


def test_check_without_the_flag_fails_and_has_no_relaxed_key(tmp_path):
    src = csv_file(tmp_path, "c", THIN_C)
    run = invoke(["check", src, "--format", "json", "--require", "simple"])
    assert run.code == 1
    assert run.err == [f"cardinal: {src}: curve 'c' is not simple"]
    assert "relaxed" not in json.loads(run.text)["curves"][0]


def test_check_text_line(tmp_path):
    src = csv_file(tmp_path, "c", THIN_C)
    run = invoke(["check", src, "--keep-simple"])
    assert run.code == 0
    assert "  relaxed             4 points" in run.text.splitlines()
    assert "relaxed" not in invoke(["check", src]).text


def test_relaxed_points_are_input_indices(tmp_path):
    rows = [THIN_C[0], THIN_C[1], THIN_C[2], THIN_C[2], *THIN_C[3:]]  # input 3 repeats 2
    src = csv_file(tmp_path, "c", rows)
    run = invoke(["check", src, "--format", "json", "--keep-simple"])
    assert run.code == 0
    (curve,) = json.loads(run.text)["curves"]
    assert [r["point"] for r in curve["relaxed"]] == [0, 4, 5, 8]
    assert curve["dropped"] == [3]  # the reader drops the closing copy itself


def test_not_simple_input_warns_and_changes_nothing(tmp_path):
    src = csv_file(tmp_path, "bowtie", BOWTIE)
    plain = invoke(["path", src])
    run = invoke(["path", src, "--keep-simple"])
    assert run.code == 0
    assert run.err == [WARNING.format(src, "bowtie")]
    assert run.out == plain.out
    quiet = invoke(["path", src, "--keep-simple", "-q"])
    assert quiet.code == 0 and quiet.err == [] and quiet.out == plain.out
    check = invoke(["check", src, "--keep-simple", "--format", "json"])
    assert check.code == 0 and json.loads(check.text)["curves"][0]["relaxed"] == []


def test_an_open_input_that_crosses_itself_is_a_polyline_in_the_warning():
    data = "".join(f"{x},{y}\n" for x, y in [[0, 0], [2, 0], [2, 1], [1, -1]])
    run = invoke(["path", "--keep-simple"], stdin=data)
    assert run.code == 0
    assert run.err == [WARNING.format("<stdin>", "stdin").replace("polygon", "polyline")]


def test_stdin_is_named_in_the_warning():
    data = "".join(f"{x},{y}\n" for x, y in [*BOWTIE, BOWTIE[0]])
    run = invoke(["path", "--keep-simple"], stdin=data)
    assert run.code == 0
    assert run.err == [WARNING.format("<stdin>", "stdin")]


def test_path_is_the_relaxed_curve(tmp_path):
    src = csv_file(tmp_path, "c", THIN_C)
    unbounded = ["--bound", "none", "--precision", "9"]
    got, closed, _ = parse_path(invoke(["path", src, "--keep-simple", *unbounded]).text)
    plain, _, _ = parse_path(invoke(["path", src, *unbounded]).text)
    assert closed and got.shape == (8, 4, 2)
    # at the tips the tangents shrink to 0.98 / 2 of the unrelaxed ones (y is negated in SVG)
    tip = 3  # segment 3 leaves input point 3, a tip
    ratio = (got[tip, 1] - got[tip, 0]) / (plain[tip, 1] - plain[tip, 0])
    np.testing.assert_allclose(ratio, 0.49, rtol=1e-6)
    # segment 1 joins two unrelaxed points: unchanged
    np.testing.assert_array_equal(got[1], plain[1])


@pytest.mark.parametrize("command", [["svg"], ["sample", "--per-segment", "4"], ["path"]])
def test_every_command_takes_the_flag(tmp_path, command):
    src = csv_file(tmp_path, "c", THIN_C)
    run = invoke([*command, src, "--keep-simple"])
    assert run.code == 0 and run.err == [] and run.out
    assert run.out != invoke([*command, src]).out


@pytest.mark.parametrize("name", REAL)
def test_real_outlines_pass_require_simple(name):
    src = str(SAMPLES / name)
    run = invoke(["check", src, "--keep-simple", "--require", "simple", "--format", "json"])
    assert run.code == 0, run.err
    for curve in json.loads(run.text)["curves"]:
        assert curve["simple"] and len(curve["relaxed"]) <= 0.05 * curve["points"]


def test_greece_needs_it():
    src = str(SAMPLES / "greece.json")
    assert invoke(["check", src, "--require", "simple"]).code == 1
    run = invoke(["check", src, "--keep-simple", "--format", "json"])
    relaxed = {c["name"]: c["relaxed"] for c in json.loads(run.text)["curves"]}
    assert 0 < len(relaxed["Greece-1"]) <= 5
    assert all(0 < r["tension"] < 2 for r in relaxed["Greece-1"])


def test_svg_show_relaxed_marks_every_relaxed_point():
    source = str(SAMPLES / "greece.json")
    report = json.loads(invoke(["check", "--keep-simple", "--format", "json", source]).out)
    relaxed = sum(len(c["relaxed"]) for c in report["curves"])
    assert relaxed > 0  # Greece's mainland crosses itself at the default tension
    from xml.etree import ElementTree

    root = ElementTree.fromstring(invoke(["svg", "--keep-simple", "--show", "relaxed", source]).out)
    svg = "{http://www.w3.org/2000/svg}"
    group = [g for g in root.iter(f"{svg}g") if g.get("class") == "overlay-relaxed"]
    assert len(group) == 1
    marks = sum(p.get("d").count("M") for p in group[0].iter(f"{svg}path"))
    assert marks == relaxed
    # without --keep-simple nothing was relaxed: the layer is empty
    plain = ElementTree.fromstring(invoke(["svg", "--show", "relaxed", source]).out)
    group = [g for g in plain.iter(f"{svg}g") if g.get("class") == "overlay-relaxed"]
    assert sum(p.get("d").count("M") for g in group for p in g.iter(f"{svg}path")) == 0


def _features(*named):
    features = [{"type": "Feature", "properties": {"name": n}, "geometry": g} for n, g in named]
    return json.dumps({"type": "FeatureCollection", "features": features})


def test_simplified_curves_of_a_set_are_kept_apart_too():
    """Two zigzags whose polylines keep 0.1 apart cross once smoothed; --simplify made each
    an obstacle that nothing relaxed, and the set crossed.  Expected by hand: they keep
    apart, and every point within the tolerance."""
    z1 = [[i, i % 2] for i in range(8)]
    z2 = [[i + 0.5, 0.6 + i % 2] for i in range(8)]
    doc = _features(("z1", {"type": "LineString", "coordinates": z1}),
                    ("z2", {"type": "LineString", "coordinates": z2}))  # fmt: skip
    base = ["check", "--simplify", "0.01", "--require", "disjoint", "-"]
    assert invoke(base, doc).code == 1  # the case: smoothed, they cross
    run = invoke([*base[:1], "--keep-simple", *base[1:], "--format", "json"], doc)
    assert run.code == 0, run.err
    curves = json.loads(run.out)["curves"]
    assert [c["max_deviation"] <= 0.01 for c in curves] == [True, True]
    assert json.loads(run.out)["intersections"] == []


def test_a_simplified_coast_leaves_an_island_out():
    """A hexagon (its six points kept) bulges over an island off one side, outside the
    input hexagon: with --keep-simple and --simplify the island stays out (shapely)."""
    import shapely.geometry

    a = np.pi / 3 * np.arange(7)
    hexagon = np.column_stack([10 * np.cos(a), 10 * np.sin(a)]).tolist()
    c = 9.3 * np.array([np.cos(np.pi / 6), np.sin(np.pi / 6)])
    island = (c + 0.1 * np.array([[0, 0], [1, 0], [0.5, 0.8], [0, 0]])).tolist()
    doc = _features(("coast", {"type": "Polygon", "coordinates": [hexagon]}),
                    ("island", {"type": "Polygon", "coordinates": [island]}))  # fmt: skip
    for extra, apart in (([], False), (["--keep-simple"], True)):
        run = invoke(["sample", "--simplify", "0.01", *extra, "--format", "geojson", "-"], doc)
        assert run.code == 0, run.err
        coast, isle = (shapely.geometry.shape(f["geometry"])
                       for f in json.loads(run.out)["features"])  # fmt: skip
        assert (not coast.intersects(isle)) == apart
