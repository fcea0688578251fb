"""``keep_simple``: simple polygons in, simple curves out, relieved locally and reproducibly.

References independent of ``spline.relax``: shapely on the input polygon and on a
dense sampling of the exact Beziers (evaluated here from the Bernstein form), and
hand-computed tensions (``2 * 0.7^k``).
"""

import numpy as np
import pytest
import shapely
from conftest import SAMPLES
from hypothesis import given, settings
from hypothesis import strategies as st

import spline
from spline.analysis.crossings import polygon_simple
from spline.relax import keep_simple
from spline.report import report

BIASES = [("natural", 0.0), ("none", 0.0), ("manual", 0.4), ("manual", -0.4)]
TENSIONS = [1.0, 2.0, 2.9]

# the doctest's thin C: its tips cross at tension 2 and need two rounds (2 * 0.7^2)
THIN_C = [[1, 0.1], [-0.53, 0.85], [-0.53, -0.85], [1, -0.1],
          [0.7, -0.07], [-0.37, -0.59], [-0.37, 0.59], [0.7, 0.07]]  # fmt: skip


def comb(teeth=5, gap=0.001, depth=3.0, width=1.0):
    """A closed comb: ``teeth`` teeth ``width`` wide, slots ``gap`` wide and ``depth`` deep."""
    total = teeth * width + (teeth - 1) * gap
    pts = [[0.0, 0.0], [total, 0.0]]
    for i in range(teeth):
        x0 = total - i * (width + gap)
        pts += [[x0, depth + 1], [x0 - width, depth + 1]]
        if i < teeth - 1:
            pts += [[x0 - width, 1.0], [x0 - width - gap, 1.0]]
    return np.array(pts)


def spiral(turns=3.0, n=40, gap=0.01):
    """A closed spiral band whose turns are ``gap`` apart."""
    a = np.linspace(0, 2 * np.pi * turns, n)
    r = 1 + a / (2 * np.pi)
    outer = np.c_[r * np.cos(a), r * np.sin(a)]
    inner = np.c_[(r - 1 + gap) * np.cos(a), (r - 1 + gap) * np.sin(a)][::-1]
    return np.concatenate([outer, inner])


def thin_c(n=12, thick=0.3, opening=0.01):
    """A closed C whose two tips are ``2 sin(opening)`` apart."""
    a = np.linspace(opening, 2 * np.pi - opening, n)
    ring = np.c_[np.cos(a), np.sin(a)]
    return np.concatenate([ring, (1 - thick) * ring[::-1]])


SHAPES = {"comb": comb(), "spiral": spiral(), "thin C": thin_c(), "small C": np.array(THIN_C)}


def bernstein(segments, m=200):
    """Dense samples ``(k * m + 1, 2)`` of the exact Beziers (Bernstein form)."""
    s = np.linspace(0, 1, m, endpoint=False)[None, :, None]
    p0, c1, c2, p1 = (segments[:, None, i] for i in range(4))
    u = 1 - s
    pts = u**3 * p0 + 3 * u * u * s * c1 + 3 * u * s * s * c2 + s**3 * p1
    return np.concatenate([pts.reshape(-1, 2), segments[-1:, 3]])


def dense_simple(curve):
    """Simplicity of a dense sampling, by shapely alone."""
    pts = bernstein(curve.segments)
    keep = np.ones(len(pts), dtype=bool)
    keep[1:] = np.any(pts[1:] != pts[:-1], axis=1)
    return shapely.LineString(pts[keep]).is_simple


OUTLINE_SAMPLES = ["greece.json", "iceland.geojson", "italy.geojson", "glyph-B.csv", "glyph-S.csv"]


def outlines():
    """Closed simple outlines of ``samples/`` (countries, glyphs); a missing one fails."""
    from cli.read import read_input
    from cli.read.model import ReadOptions

    found = []
    for name in OUTLINE_SAMPLES:
        found += read_input(name, (SAMPLES / name).read_bytes(), ReadOptions())
    return [c for c in found if c.closed]


@pytest.mark.parametrize("name", sorted(SHAPES))
def test_generated_shapes_cross_before_and_not_after(name):
    p = SHAPES[name]
    assert shapely.LinearRing(p).is_simple
    crossed = 0
    for bias, b in BIASES:
        for t in TENSIONS:
            kw = {"closed": True, "tension": t, "bias": bias, "bias_value": b}
            crossed += not report(spline.build(p, **kw)).simple
            r = keep_simple(p, **kw)
            assert r.polygon_simple and r.simple
            assert report(r.curve).simple
            assert dense_simple(r.curve)
            assert np.all(r.tension <= t) and np.all(r.tension >= 0)
    assert crossed >= 3  # the shapes are hard: several requests cross themselves


@pytest.mark.parametrize("bias, b", BIASES[:3])
def test_real_outlines_stay_simple(bias, b):
    found = outlines()
    assert {c.source for c in found} == set(OUTLINE_SAMPLES)
    for item in found:
        for t in TENSIONS:
            r = keep_simple(item.points, closed=True, tension=t, bias=bias, bias_value=b)
            assert r.polygon_simple, item.name
            assert report(r.curve).simple, (item.name, bias, t)
            assert len(r.relaxed) <= 0.7 * len(item.points)


def test_thin_c_golden():
    r = keep_simple(THIN_C, closed=True, tension=2, bound=None)  # the paper's curve
    assert r.relaxed.tolist() == [0, 3, 4, 7] and r.rounds == 2
    want = np.full(8, 2.0)
    want[[0, 3, 4, 7]] = 2 * 0.7 * 0.7
    np.testing.assert_allclose(r.tension, want, rtol=1e-15)
    np.testing.assert_array_equal(r.requested, np.full(8, 2.0))


@pytest.mark.parametrize("bias, b", BIASES)
def test_open_spiral(bias, b):
    p = spiral()  # open: the band's two ends stay apart
    assert shapely.LineString(p).is_simple
    assert not report(spline.build(p, bias=bias, bias_value=b)).simple
    r = keep_simple(p, bias=bias, bias_value=b)
    assert r.simple and report(r.curve).simple and dense_simple(r.curve)
    assert 0 < len(r.relaxed) <= 0.4 * len(p)


@pytest.mark.parametrize("bias, b", BIASES)
def test_locality_far_points_keep_the_requested_tension(bias, b):
    p = thin_c(n=40, opening=0.004)  # 80 points; the tips meet near (0.85, 0)
    kw = {"closed": True, "tension": 2.5, "bias": bias, "bias_value": b}
    assert not report(spline.build(p, **kw)).simple
    r = keep_simple(p, **kw)
    assert r.simple
    near = np.hypot(p[:, 0] - 0.85, p[:, 1]) < 0.4  # the tips and their neighbours
    assert near.sum() <= 12
    assert 0 < len(r.relaxed) and near[r.relaxed].all()
    np.testing.assert_array_equal(r.tension[~near], 2.5)  # exactly


@pytest.mark.parametrize("name", sorted(SHAPES))
def test_idempotent(name):
    p = SHAPES[name]
    r = keep_simple(p, closed=True, bias="none", tension=2.0)
    again = spline.build(p, closed=True, bias="none", tension=r.tension)
    np.testing.assert_array_equal(again.segments, r.curve.segments)
    twice = keep_simple(p, closed=True, bias="none", tension=r.tension)
    assert twice.rounds == 0 and len(twice.relaxed) == 0
    np.testing.assert_array_equal(twice.tension, r.tension)


def test_deterministic_and_independent_of_the_start_point():
    p = spiral()
    first = keep_simple(p, closed=True, bias="manual", bias_value=0.4, tension=2.9)
    second = keep_simple(p, closed=True, bias="manual", bias_value=0.4, tension=2.9)
    np.testing.assert_array_equal(first.curve.segments, second.curve.segments)
    np.testing.assert_array_equal(first.tension, second.tension)
    n = len(p)
    for shift in (1, 17):
        rolled = keep_simple(np.roll(p, -shift, axis=0), closed=True, bias="manual",
                             bias_value=0.4, tension=2.9)  # fmt: skip
        assert sorted(((rolled.relaxed + shift) % n).tolist()) == first.relaxed.tolist()
        np.testing.assert_allclose(np.roll(rolled.tension, shift), first.tension, rtol=1e-12)


def test_not_simple_input_is_left_alone():
    bowtie = [[0, 0], [2, 2], [2, 0], [0, 2]]
    r = keep_simple(bowtie, closed=True)
    assert not r.polygon_simple and not r.simple and r.rounds == 0 and len(r.relaxed) == 0
    np.testing.assert_array_equal(r.curve.segments, spline.build(bowtie, closed=True).segments)
    np.testing.assert_array_equal(r.tension, np.full(4, 2.0))


def test_repeated_points_keep_input_indices():
    p = np.array(THIN_C)
    doubled = np.insert(p, 2, p[2], axis=0)  # input point 3 repeats point 2
    r = keep_simple(np.concatenate([doubled, doubled[:1]]), closed=True)  # and a closing copy
    assert r.relaxed.tolist() == [0, 4, 5, 8]
    assert len(r.tension) == 10 and r.tension[9] == r.tension[0] and r.tension[3] == 2.0
    again = spline.build(np.concatenate([doubled, doubled[:1]]), closed=True, tension=r.tension)
    np.testing.assert_array_equal(again.segments, r.curve.segments)


def test_no_multiplying_rounds_goes_straight_to_zero():
    r = keep_simple(THIN_C, closed=True, max_rounds=0)
    assert r.simple and r.rounds == 1
    np.testing.assert_array_equal(r.tension[r.relaxed], 0.0)
    # at zero tension both segments at a relaxed point leave it along their chords
    seg = r.curve.segments
    np.testing.assert_array_equal(seg[0, 1], seg[0, 0])


def test_per_point_request_is_a_ceiling():
    t = np.linspace(1.0, 2.9, len(SHAPES["spiral"]))
    r = keep_simple(SHAPES["spiral"], closed=True, tension=t)
    assert r.simple
    np.testing.assert_array_equal(r.requested, t)
    assert np.all(r.tension <= t)
    untouched = np.setdiff1d(np.arange(len(t)), r.relaxed)
    np.testing.assert_array_equal(r.tension[untouched], t[untouched])


@pytest.mark.parametrize(
    "kw, word",
    [
        ({"max_rounds": -1}, "max_rounds"),
        ({"factor": 1.0}, "factor"),
        ({"tolerance": 0.0}, "tolerance"),
        ({"tension": -1}, "tension"),
    ],  # fmt: skip
)
def test_bad_arguments_name_themselves(kw, word):
    with pytest.raises(spline.SplineError, match=f"`{word}`"):
        keep_simple(THIN_C, closed=True, **kw)


def test_polygon_simple_golden():
    square = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], dtype=float)
    assert polygon_simple(square, True) and polygon_simple(square, False)
    assert not polygon_simple(square[[0, 2, 1, 3]], True)  # a bow tie
    assert not polygon_simple(np.array([[0, 0], [2, 0], [1, 0]], float), False)  # turns back
    assert not polygon_simple(np.concatenate([square, square[:1]]), False)  # back at its start
    assert polygon_simple(np.array([[0, 0], [0, 0], [1, 0], [1, 1]], float), True)  # a repeat


@st.composite
def stars(draw):
    """Star-shaped polygons (simple by construction) with narrow inlets."""
    n = draw(st.integers(8, 40))
    gaps = draw(st.lists(st.floats(0.05, 1.0), min_size=n, max_size=n))
    a = np.cumsum(gaps)
    a = 2 * np.pi * a / (a[-1] + draw(st.floats(0.05, 1.0)))
    r = np.array(draw(st.lists(st.floats(0.05, 1.0), min_size=n, max_size=n)))
    return np.c_[r * np.cos(a), r * np.sin(a)]


@settings(max_examples=60, deadline=None)
@given(stars(), st.sampled_from(BIASES), st.sampled_from(TENSIONS))
def test_property_stars_simple_in_simple_out(p, bias, t):
    assert shapely.LinearRing(p).is_simple
    r = keep_simple(p, closed=True, tension=t, bias=bias[0], bias_value=bias[1])
    assert r.polygon_simple and r.simple and report(r.curve).simple
    steps = np.log(r.tension[r.relaxed] / t) / np.log(0.7)  # 2 * 0.7^k or 0
    whole = np.isclose(steps, np.round(steps)) | (r.tension[r.relaxed] == 0)
    assert whole.all() and np.all(r.tension[r.relaxed] < t)


class _Whole:
    """A stand-in for ``spline.analysis.crossings.Search`` holding the former search's crossings."""

    def __init__(self, crossings):
        self.crossings = crossings


def _former(segments, closed, tol, size, shape=None):
    from crossings_reference import self_intersections as reference

    return _Whole(reference(segments, closed, tol, size))


def _relaxed_both_ways(monkeypatch, points, **kw):
    import spline.relax

    now = keep_simple(points, **kw)
    with monkeypatch.context() as m:
        m.setattr(spline.relax, "search", _former)
        m.setattr(spline.relax, "search_again", lambda last, seg, tol, size, shape=None:
                  _former(seg, kw.get("closed", False), tol, size))  # fmt: skip
        before = keep_simple(points, **kw)
    return now, before


def _assert_same(now, before):
    np.testing.assert_array_equal(now.tension, before.tension)
    np.testing.assert_array_equal(now.relaxed, before.relaxed)
    np.testing.assert_array_equal(now.curve.segments, before.curve.segments)
    assert (now.rounds, now.simple, now.polygon_simple) == (
        before.rounds, before.simple, before.polygon_simple)  # fmt: skip


@pytest.mark.parametrize("bias, b", BIASES[:3])
def test_same_relief_as_whole_former_searches_on_samples(monkeypatch, bias, b):
    relieved = 0
    for item in outlines():
        for t in TENSIONS:
            kw = {"closed": True, "tension": t, "bias": bias, "bias_value": b}
            now, before = _relaxed_both_ways(monkeypatch, item.points, **kw)
            _assert_same(now, before)
            relieved += now.rounds > 0
    assert relieved >= 3  # some of them needed rounds of relief


@pytest.mark.parametrize("name", sorted(SHAPES))
def test_same_relief_as_whole_former_searches_on_hard_shapes(monkeypatch, name):
    for bias, b in BIASES:
        now, before = _relaxed_both_ways(monkeypatch, SHAPES[name], closed=True, tension=2.9,
                                         bias=bias, bias_value=b)  # fmt: skip
        _assert_same(now, before)


def _walks(seed, m):
    rng = np.random.default_rng(seed)
    out = []
    for k in range(m):
        n = int(rng.integers(3, 14))
        p = np.cumsum(rng.normal(size=(n, 2)), axis=0) + rng.uniform(-30, 30, 2)
        if len(np.unique(p, axis=0)) >= 3:
            out.append((p, bool(k % 2)))
    return out


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_settled_is_keep_simple_of_each_curve_that_has_nothing_to_relax(seed):
    from spline.relax import settled

    items = _walks(seed, 60)
    items.append((np.array([[0, 0], [1, 1], [1, 0], [0, 1]], dtype=float), True))  # a bowtie
    items.append((np.array([[0, 0], [1, 0], [1, 1], [0, 1]], dtype=float) * 5, True))
    curves = [spline.build(p, closed=c) for p, c in items]
    done = settled(curves)
    # some curves keep their request, some have a polygon that crosses itself, some relax
    kinds = {(r.polygon_simple, r.simple) if r is not None else None for r in done}
    assert kinds == {(True, True), (False, False), None}
    for (p, closed), r in zip(items, done, strict=True):
        alone = keep_simple(p, closed=closed)
        if r is None:
            assert alone.rounds > 0 or not alone.simple  # there was something to relax
            continue
        assert (r.rounds, r.polygon_simple, r.simple) == (0, alone.polygon_simple, alone.simple)
        assert np.array_equal(r.curve.segments, alone.curve.segments)
        for field in ("tension", "requested", "relaxed"):
            assert np.array_equal(getattr(r, field), getattr(alone, field))
