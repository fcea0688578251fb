"""The piece search against the former fine-flattening search (``crossings_reference``).

Every curve of ``samples/`` that the command line reads, at three settings, and
seeded random scribbles: the same overlap flag, the same ``simple``, every
former crossing found again (within ``1e-6 E``), and every new one either a
former one or a genuine crossing, checked here on the Bernstein form.
``search_again`` after a local change is compared with a whole search.
"""

import numpy as np
import pytest
from conftest import SAMPLES
from crossings_reference import self_intersections as reference
from exact_loops import exact_loop_size

import spline
from spline.analysis.crossings import search, search_again, self_intersections
from spline.analysis.crossings.loops import CUSP
from spline.region import extent

SUFFIXES = (".csv", ".tsv", ".txt", ".json", ".geojson")
SETTINGS = [{}, {"tension": 2.9, "bias": "none"}, {"tension": 8.0}]


def bezier(seg, s):
    u = 1 - s
    return u**3 * seg[0] + 3 * u * u * s * seg[1] + 3 * u * s * s * seg[2] + s**3 * seg[3]


def sample_curves():
    from cli.read import read_input
    from cli.read.model import ReadOptions

    found = []
    for path in sorted(SAMPLES.iterdir()):
        if path.suffix in SUFFIXES:
            curves = read_input(path.name, path.read_bytes(), ReadOptions())
            found += [(path.name, c) for c in curves]
    return found


def scribbles(count=150, seed=7):
    rng = np.random.default_rng(seed)
    for trial in range(count):
        m = int(rng.integers(3, 40))
        walk = np.cumsum(rng.normal(size=(m, 2)), axis=0)
        pts = walk if trial % 2 else rng.uniform(-5, 5, (m, 2))
        if trial % 5 == 0:
            pts = np.round(pts)  # points visited twice, crossings at joints
        tension = float(rng.choice([0.5, 1.0, 2.0, 4.0, 8.0]))
        bias = ("natural", "none")[trial % 2]
        if len(np.unique(pts, axis=0)) >= 3:
            yield spline.build(pts, closed=bool(trial % 3), tension=tension, bias=bias)


def assert_agree(curve):
    size = extent(curve.segments)
    if size == 0:
        return
    tol = 1e-6 * size
    new = self_intersections(curve.segments, curve.closed, tol, size)
    old = reference(curve.segments, curve.closed, tol, size)
    assert new.overlap == old.overlap
    assert (len(new.point) == 0) == (len(old.point) == 0) or new.overlap
    if new.overlap:
        return
    if len(old.point):
        d = np.hypot(*(new.point[:, None] - old.point[None]).transpose(2, 0, 1))
        # every former crossing found again, but a loop below the floor (a cusp, in exact
        # arithmetic on the stored control points)
        for e in np.flatnonzero(d.min(axis=0, initial=np.inf) > 1e-6 * size):
            assert old.first[e] == old.second[e]
            assert exact_loop_size(curve.segments[old.first[e]]) <= 2 * CUSP * size
        extra = np.flatnonzero(d.min(axis=1) > 1e-6 * size)
    else:
        extra = np.arange(len(new.point))
    k = len(curve.segments)
    for e in extra:  # found only now: a genuine crossing of two distinct branches
        i, s, j, u = new.first[e], new.s[e], new.second[e], new.u[e]
        p, q = bezier(curve.segments[i], s), bezier(curve.segments[j], u)
        assert np.hypot(*(p - q)) <= 1e-10 * size
        gap = abs((i + s) - (j + u))
        assert min(gap, k - gap) > 1e-3 if curve.closed else gap > 1e-3


@pytest.mark.parametrize("setting", range(len(SETTINGS)))
def test_samples_agree_with_the_former_search(setting):
    curves = sample_curves()
    assert len({name for name, _ in curves}) >= 15
    crossed = 0
    for _, item in curves:
        c = spline.build(item.points, closed=item.closed, **SETTINGS[setting])
        assert_agree(c)
        crossed += not report_simple(c)
    assert crossed >= 1


def report_simple(c):
    size = extent(c.segments)
    found = self_intersections(c.segments, c.closed, 1e-6 * size, size)
    return len(found.point) == 0 and not found.overlap


def test_scribbles_agree_with_the_former_search():
    crossed = 0
    for c in scribbles():
        assert_agree(c)
        crossed += not report_simple(c)
    assert crossed >= 50


@pytest.mark.parametrize("n", [40, 301])
def test_back_and_forth_is_an_overlap(n):
    pts = np.array([[0.0, 0.0], [1.0, 0.0]] * (n // 2) + [[0.0, 0.0]] * (n % 2))
    c = spline.build(pts)
    size = extent(c.segments)
    new = self_intersections(c.segments, False, 1e-6 * size, size)
    assert new.overlap and new.overlap == reference(c.segments, False, 1e-6 * size, size).overlap


def test_star_polygon_agrees():
    k = np.arange(61)
    a = 2 * np.pi * ((k * 17) % 61) / 61  # {61/17}: 61 * 16 crossings of the chords
    assert_agree(spline.build(np.c_[np.cos(a), np.sin(a)], closed=True, tension=0.0))
    assert_agree(spline.build(np.c_[np.cos(a), np.sin(a)], closed=True))


def test_star_polygon_chords_cross_where_the_lines_do():
    n, step = 61, 17
    k = np.arange(n)
    a = 2 * np.pi * ((k * step) % n) / n
    c = spline.build(np.c_[np.cos(a), np.sin(a)], closed=True, tension=0.0)
    found = self_intersections(c.segments, True, 1e-6 * 2.0, 2.0)
    assert len(found.point) == n * (step - 1)  # a regular star {n/m} has n (m - 1)
    radius = np.hypot(*found.point.T)
    # by hand: chords at cos(pi m / n) from the centre, normals 2 pi r / n apart, cross at
    # cos(pi m / n) / cos(pi (m - r) / n), r = 1 .. m - 1
    rings = np.cos(np.pi * step / n) / np.cos(np.pi * (step - np.arange(1, step)) / n)
    assert np.abs(radius[:, None] - rings[None]).min(axis=1).max() < 1e-9


@pytest.mark.parametrize("seed", range(6))
def test_search_again_is_the_whole_search(seed):
    rng = np.random.default_rng(seed)
    pts = np.cumsum(rng.normal(size=(60, 2)), axis=0)
    tension = np.full(60, 2.5)
    closed = bool(seed % 2)
    c = spline.build(pts, closed=closed, tension=tension)
    size = extent(c.segments)
    before = search(c.segments, closed, 1e-6 * size, size)
    tension[rng.choice(60, 6, replace=False)] *= 0.3
    d = spline.build(pts, closed=closed, tension=tension)
    again = search_again(before, d.segments, 1e-6 * size, size).crossings
    whole = search(d.segments, closed, 1e-6 * size, size).crossings
    assert again.overlap == whole.overlap and len(whole.point) >= 1
    for x, y in zip(again[:5], whole[:5], strict=True):
        np.testing.assert_array_equal(x, y)


def test_progress_rises_to_one_and_changes_nothing():
    c = next(x for x in scribbles(40) if not report_simple(x))
    size = extent(c.segments)
    seen = []
    with_hook = self_intersections(c.segments, c.closed, 1e-6 * size, size, progress=seen.append)
    without = self_intersections(c.segments, c.closed, 1e-6 * size, size)
    assert seen[-1] == 1.0 and seen == sorted(seen) and all(0 <= f <= 1 for f in seen)
    assert len(seen) >= 2
    for x, y in zip(with_hook[:5], without[:5], strict=True):
        np.testing.assert_array_equal(x, y)


@pytest.mark.parametrize("cut", [0.01, 0.16])
def test_the_crowded_cut_finds_what_one_cut_for_all_finds(monkeypatch, cut):
    """Pieces cut as each segment's crowd needs (the default) and one cut for every
    segment (``FLAT = COARSE``) give the same crossings, on scribbles of every kind."""
    import spline.analysis.crossings.pieces as pieces

    curves = [c for c in scribbles(60, seed=11) if extent(c.segments) > 0]
    default = [self_intersections(c.segments, c.closed, 1e-6 * extent(c.segments),
                                  extent(c.segments)) for c in curves]  # fmt: skip
    monkeypatch.setattr(pieces, "FLAT", cut)
    monkeypatch.setattr(pieces, "COARSE", cut)
    crossed = 0
    for c, d in zip(curves, default, strict=True):
        size = extent(c.segments)
        u = self_intersections(c.segments, c.closed, 1e-6 * size, size)
        assert u.overlap == d.overlap and len(u.point) == len(d.point)
        if len(d.point):
            # within the tolerance: a touch or a grazing crossing is placed only to about
            # RESIDUAL E over its angle (module notes), from wherever Newton started
            gap = np.hypot(*(u.point[:, None] - d.point[None]).transpose(2, 0, 1))
            assert gap.min(axis=0).max() <= 1e-6 * size and gap.min(axis=1).max() <= 1e-6 * size
            crossed += 1
    assert crossed >= 20  # the scribbles do cross
