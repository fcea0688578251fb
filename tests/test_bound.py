"""The bound on natural bias: its guarantee, its form, and what check and svg say about it.

Expected values come from the paper's unbounded curve (``bound=None``, itself
checked against ``paper_reference``), from an independent distance to the
chord, and from hand-made inputs.
"""

from __future__ import annotations

import json
import re

import numpy as np
import pytest
from conftest import SAMPLES, bezier_points, invoke, sample_curves
from hypothesis import given, settings
from hypothesis import strategies as st

import spline
from cli.write.report_json import segment_json
from spline.analysis.records import records
from spline.report import report

# the example: tangents nearly parallel and perpendicular to the middle chord
WIDE = [[0, 0], [-1.3, 0.63], [-1.33, -0.35], [-3.45, 1.3]]
S = np.linspace(0.0, 1.0, 513)


def strays(segments: np.ndarray) -> np.ndarray:
    """Per segment: the largest distance of its points (513 per segment) from its chord."""
    a, b = segments[:, 0], segments[:, 3]
    q = bezier_points(segments, S)  # (k, m, 2)
    d = (b - a)[:, None, :]
    w = q - a[:, None, :]
    u = np.clip((w * d).sum(-1) / (d * d).sum(-1), 0.0, 1.0)
    return np.hypot(*(w - u[..., None] * d).transpose(2, 0, 1)).max(axis=1)


def chords(segments: np.ndarray) -> np.ndarray:
    return np.hypot(*(segments[:, 3] - segments[:, 0]).T)


noisy = st.builds(
    lambda n, seed, noise, closed: (
        np.cumsum(np.random.default_rng(seed).normal(size=(n, 2)), axis=0)
        + noise * np.random.default_rng(seed + 1).normal(size=(n, 2)),
        closed,
    ),
    st.integers(3, 60),
    st.integers(0, 2**31),
    st.sampled_from([0.0, 0.3, 3.0]),
    st.booleans(),
)


@settings(max_examples=300, deadline=None)
@given(noisy)
def test_no_default_segment_strays_farther_from_its_chord_than_its_length(case):
    points, closed = case
    c = spline.build(points, closed=closed)
    far = strays(c.segments)
    assert (far <= chords(c.segments) * (1 + 1e-12)).all()


def test_the_unbounded_rule_strays_far_on_the_same_kind_of_input():
    """The property above fails without the bound (so it tests something)."""
    far = spline.build(WIDE, bound=None)
    assert strays(far.segments)[1] > 10 * chords(far.segments)[1]
    assert strays(spline.build(WIDE).segments)[1] <= chords(far.segments)[1]


@settings(max_examples=200, deadline=None)
@given(noisy, st.sampled_from([0.5, 1.0, 2.0, 3.0]))
def test_a_bounded_segment_is_the_papers_at_a_lower_tension_on_it_alone(case, bound):
    points, closed = case
    free = spline.build(points, closed=closed, bound=None)
    tight = spline.build(points, closed=closed, bound=bound)
    h = chords(free.segments)
    larger = free.natural.max(axis=1)
    # the factor from the paper's magnitudes, as the README states it
    factor = np.where(larger > bound * h, bound * h / larger, 1.0)
    clear = np.abs(larger - bound * h) > 1e-9 * h  # ties are rounding's to decide
    np.testing.assert_array_equal(tight.bounded[clear], (factor < 1)[clear])
    factor = np.where(tight.bounded, bound * h / larger, 1.0)
    for j in (1, 2):  # both handles, directions kept, lengths scaled by the one factor
        end = 0 if j == 1 else 3
        want = free.segments[:, end] + factor[:, None] * (
            free.segments[:, j] - free.segments[:, end]
        )
        np.testing.assert_allclose(tight.segments[:, j], want, rtol=1e-12, atol=1e-12 * h.max())
    np.testing.assert_array_equal(tight.segments[:, [0, 3]], free.segments[:, [0, 3]])
    assert not (tight.quadratic & tight.bounded).any()
    np.testing.assert_array_equal(tight.quadratic, free.quadratic & ~tight.bounded)


def test_the_default_is_two_chords_and_none_is_the_paper():
    assert spline.DEFAULT_BOUND == 2.0
    free = spline.build(WIDE, bound=None)
    np.testing.assert_array_equal(
        spline.build(WIDE, bound=2.0).segments, spline.build(WIDE).segments
    )
    assert not free.bounded.any() and free.bound is None
    # the middle segment: 57 chords each way unbounded
    h = chords(free.segments)[1]
    assert free.natural[1].min() > 50 * h
    assert spline.build(WIDE).bounded.tolist() == [False, True, False]


def test_none_and_manual_are_not_bounded():
    for bias in ("none", "manual"):
        c = spline.build(WIDE, bias=bias, bound=0.01)  # accepted, and idle
        assert c.bound is None and not c.bounded.any()
        np.testing.assert_array_equal(c.segments, spline.build(WIDE, bias=bias).segments)


@pytest.mark.parametrize("bad", [0, -1.0, float("inf"), float("nan"), "2", True])
def test_a_bad_bound_is_refused(bad):
    with pytest.raises(spline.SplineError, match="`bound` must be"):
        spline.build(WIDE, bound=bad)


def test_clean_outlines_hardly_change():
    """At most 1% of the segments of the real outlines and glyphs are bounded."""
    total = bounded = 0
    for name in ("greece.json", "iceland.geojson", "italy.geojson", "glyph-B.csv", "glyph-S.csv"):
        for points, closed in sample_curves(name):
            c = spline.build(points, closed=closed)
            total += len(c.segments)
            bounded += int(c.bounded.sum())
    assert total > 1300
    assert bounded <= 0.01 * total, (bounded, total)


def test_segment_info_says_which_segments_were_bounded():
    r = report(spline.build(WIDE))
    assert [s["bounded"] for s in r.segment_info] == [False, True, False]
    assert segment_json(r.table) == json.dumps(records(r.table))
    # the equivalent tension of the bounded segment is the one it is drawn with
    free = report(spline.build(WIDE, bound=None))
    c = spline.build(WIDE, bound=None)
    h = chords(c.segments)[1]
    want = free.segment_info[1]["tension"] * 2 * h / c.natural[1].max()
    assert r.segment_info[1]["tension"] == pytest.approx(want, rel=1e-12)


CSV = "x,y\n" + "".join(f"{x},{y}\n" for x, y in WIDE)


def test_check_text_counts_the_bounded_segments():
    lines = invoke(["check"], CSV).text.splitlines()
    assert "  bounded             1 segment" in lines
    bbox = next(line for line in lines if line.startswith("  bbox"))
    x0, _, x1, _ = map(float, bbox.split()[1:])
    assert x0 >= -3.45 - 0.1 and x1 <= 0.1  # the points' box, give or take
    assert not any(
        "bounded" in line for line in invoke(["check", "--bound", "none"], CSV).text.splitlines()
    )
    assert not any(
        "bounded" in line for line in invoke(["check", "--bias", "none"], CSV).text.splitlines()
    )


def test_bound_on_the_command_line():
    def segs(*args):
        run = invoke(["check", "--format", "json", *args], CSV)
        assert run.code == 0, run.err
        return [s["bounded"] for s in json.loads(run.text)["curves"][0]["segment_info"]]

    assert segs() == [False, True, False]
    assert segs("--bound", "none") == [False, False, False]
    assert segs("--bound", "0.1") == [True, True, True]
    path = invoke(["path", "--precision", "12", "--bound", "NONE"], CSV).text
    free = spline.build(WIDE, bound=None)
    # M.. Q.. C c1 c2 end Q..: the middle segment, y drawn down
    middle = re.split("[MQC]", path)[3]
    got = np.array([float(v) for v in re.split("[ ,]", middle.strip())]).reshape(3, 2)
    np.testing.assert_allclose(got, free.segments[1, 1:] * [1, -1], atol=1e-11)


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--bound", "0"], "--bound: '0' is not a number > 0 or none"),
        (["--bound", "-2"], "--bound: '-2' is not a number > 0 or none"),
        (["--bound", "inf"], "--bound: 'inf' is not a number > 0 or none"),
        (["--bound", "2", "--bias", "none"], "--bound 2 has no effect with --bias none"),
        (
            ["--bound", "none", "--bias-value", "0.2"],
            "--bound none has no effect with --bias manual",
        ),
    ],
)
def test_bound_usage_errors(args, message):
    run = invoke(["path", *args], CSV)
    assert run.code == 2
    assert len(run.err) == 1 and run.err[0].startswith(f"cardinal: {message}"), run.err


def test_compare_natural_takes_the_bound_with_another_main_bias(tmp_path):
    def compared(*bound):
        out = tmp_path / "c.svg"
        run = invoke(["svg", "--bias", "none", "--compare", "natural", *bound, "-o", str(out)], CSV)
        assert run.code == 0, run.err
        text = out.read_text()
        layer = text[text.index('class="compare compare-1"') :]
        return layer[layer.index(' d="') + 4 :].split('"')[0]

    assert compared("--bound", "none") != compared()  # the bound reaches the comparison
    assert compared("--bound", "2") == compared()


def test_svg_show_bounded_draws_the_bounded_segments(tmp_path):
    out = tmp_path / "b.svg"
    assert invoke(["svg", "--show", "bounded", "-o", str(out)], CSV).code == 0
    text = out.read_text()
    layer = text[text.index('class="overlay-bounded"') :]
    d = layer[layer.index(' d="') + 4 :]
    d = d[: d.index('"')]
    assert d.count("M") == 1 and d.count("C") == 1  # the middle segment, alone
    start = [float(v) for v in d[1 : d.index("C")].split(",")]
    assert start == pytest.approx([-1.3, -0.63])  # y drawn down
    assert invoke(["svg", "--show", "bounded", "--bound", "none", "-o", str(out)], CSV).code == 0
    text = out.read_text()
    layer = text[text.index('class="overlay-bounded"') :].split("</g>")[0]
    assert " d=" not in layer.replace(' d="M0,0"', "")  # nothing bounded, nothing drawn


def test_the_samples_bound_what_the_reference_says():
    for name in ("iceland.geojson", "triangles.json"):
        run = invoke(["check", "--format", "json", str(SAMPLES / name)])
        for c, (points, closed) in zip(
            json.loads(run.text)["curves"], sample_curves(name), strict=True
        ):
            free = spline.build(points, closed=closed, bound=None)
            want = free.natural.max(axis=1) > 2 * chords(free.segments)
            assert [s["bounded"] for s in c["segment_info"]] == want.tolist()
