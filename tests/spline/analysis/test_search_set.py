"""One crossing search and one report over a set of curves, against each curve alone.

The set's answers are the single-curve ones, bit for bit: every sample curve
and seeded scribbles put together in one set (open and closed, natural and no
bias, repeated points, the same curve twice at two places, a tiny curve next
to a large one), compared field by field with ``search`` and ``report`` of
each curve alone.  The single-curve search is itself checked against the
former fine-flattening search in ``test_crossings_reference``.
"""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from test_crossings_reference import SETTINGS, sample_curves, scribbles

import spline
from spline.analysis.crossings import search_set, self_intersections
from spline.points import offsets_of
from spline.region import extent
from spline.report import crossing_tolerance, report, reports


def _same(found, c, curve, tol, size):
    alone = self_intersections(curve.segments, curve.closed, tol, size)
    own = found.one(c)
    assert own.overlap == alone.overlap
    for a, b in zip(own[:5], alone[:5], strict=True):
        assert np.array_equal(a, b)


def _set_of(curves):
    seg = np.concatenate([c.segments for c in curves])
    offsets = offsets_of([len(c.segments) for c in curves])
    size = np.array([extent(c.segments) for c in curves])
    tol = np.array([crossing_tolerance(c.segments, e) for c, e in zip(curves, size, strict=True)])
    closed = np.array([c.closed for c in curves])
    return seg, offsets, closed, tol, size


def _check_set(curves):
    seg, offsets, closed, tol, size = _set_of(curves)
    found = search_set(seg, offsets, closed, tol, size)
    assert found.offsets[-1] == len(found.point) and np.all(np.diff(found.curve) >= 0)
    for c, curve in enumerate(curves):
        _same(found, c, curve, float(tol[c]), float(size[c]))
    return found


def _built_samples(setting):
    return [spline.build(item.points, closed=item.closed, **SETTINGS[setting])
            for _, item in sample_curves()]  # fmt: skip


@pytest.mark.parametrize("setting", range(len(SETTINGS)))
def test_every_sample_in_one_set_is_each_sample_alone(setting):
    curves = _built_samples(setting)
    assert len(curves) >= 15
    found = _check_set(curves)
    assert found.overlap.any() or len(found.point)  # something to find


def test_scribbles_and_copies_in_one_set():
    curves = list(scribbles(60, seed=3))
    far = [spline.build(c.points + 1e3, closed=c.closed) for c in curves[:10]]
    twice = curves[:10]  # the same curves again: not retraces of one another
    tiny = [spline.build(c.points * 1e-6, closed=c.closed) for c in curves[10:15]]
    found = _check_set(curves + far + twice + tiny)
    assert len(found.point) > 20


def test_a_pair_of_curves_is_never_a_self_intersection():
    a = spline.build([[0, 0], [4, 0], [4, 1], [0, 1]], closed=True)
    b = spline.build([[2, -1], [3, -1], [3, 3], [2, 3]], closed=True)  # crosses a four times
    found = _check_set([a, b])
    assert len(found.point) == 0 and not found.overlap.any()


@settings(max_examples=40, deadline=None)
@given(st.lists(st.tuples(st.integers(3, 25), st.booleans(), st.integers(0, 2**31)),
                min_size=1, max_size=8))  # fmt: skip
def test_random_sets(spec):
    curves = []
    for n, closed, seed in spec:
        rng = np.random.default_rng(seed)
        pts = np.cumsum(rng.normal(size=(n, 2)), axis=0) + rng.uniform(-20, 20, 2)
        if len(np.unique(pts, axis=0)) >= 3:
            curves.append(spline.build(pts, closed=closed))
    if curves:
        _check_set(curves)


def test_reports_of_a_set_are_the_reports_of_each():
    curves = _built_samples(0) + list(scribbles(40, seed=5))
    curves.append(spline.build([[0, 0], [1e-250, 0], [1e-250, 1e-250]], closed=True))  # rescaled
    together = reports(curves)
    assert len(together) == len(curves)
    for r, c in zip(together, curves, strict=True):
        alone = report(c)
        assert r.as_dict() == alone.as_dict()
        assert all(np.array_equal(a, b) for f, g in zip(r.located, alone.located, strict=True)
                   for a, b in zip(f, g, strict=True))  # fmt: skip


def test_reports_take_one_tolerance_for_all():
    curves = list(scribbles(10, seed=9))
    for r, c in zip(reports(curves, tolerance=1e-3), curves, strict=True):
        assert r.as_dict() == report(c, tolerance=1e-3).as_dict()


def test_reports_refuse_what_report_refuses():
    with pytest.raises(spline.SplineError, match="spline.Curve"):
        reports([spline.build([[0, 0], [1, 1]]), "curve"])
    with pytest.raises(spline.SplineError, match="tolerance"):
        reports([spline.build([[0, 0], [1, 1]])], tolerance=-1.0)
    assert reports([]) == []


@pytest.mark.parametrize(("slab", "ask", "query"), [(64, 1 << 15, 1 << 10), (500, 2000, 37)])
def test_slab_by_slab_is_one_tree(monkeypatch, slab, ask, query):
    import spline.analysis.crossings as crossings

    curves = list(scribbles(30, seed=11))
    curves.append(spline.build(np.array([[0.0, 0.0], [1.0, 0.0]] * 40)))  # a stretch retraced
    seg, offsets, closed, tol, size = _set_of(curves)
    whole = search_set(seg, offsets, closed, tol, size)
    monkeypatch.setattr(crossings, "_SLAB", slab)  # many slabs, and pieces wider than a slab
    monkeypatch.setattr(crossings, "_ASK", ask)  # and the members' pieces asked in blocks
    monkeypatch.setattr(crossings, "_QUERY", query)
    slabs = search_set(seg, offsets, closed, tol, size)
    assert len(whole.point) > 20
    for a, b in zip(whole, slabs, strict=True):
        assert np.array_equal(a, b)


@pytest.mark.parametrize(("vertices", "segments"), [(2000, 1 << 14), (2000, 40), (1, 1)])
def test_gate_groups_and_pair_batches_change_nothing(monkeypatch, vertices, segments):
    import spline.analysis.crossings as crossings

    curves = list(scribbles(30, seed=17))
    curves.append(spline.build(np.array([[0.0, 0.0], [1.0, 0.0]] * 40)))  # a stretch retraced
    seg, offsets, closed, tol, size = _set_of(curves)
    monkeypatch.setattr(crossings, "_VERTICES", 1 << 30)  # one group, one batch
    monkeypatch.setattr(crossings, "_SEGMENTS", 1 << 30)
    whole = search_set(seg, offsets, closed, tol, size)
    # many gate groups in one batch; batches of a few groups; a curve a group and a batch
    monkeypatch.setattr(crossings, "_VERTICES", vertices)
    monkeypatch.setattr(crossings, "_SEGMENTS", segments)
    parts = search_set(seg, offsets, closed, tol, size)
    assert len(whole.point) > 20 and whole.overlap.any()
    for a, b in zip(whole, parts, strict=True):
        assert np.array_equal(a, b)


def test_newton_in_blocks_is_newton_at_once(monkeypatch):
    import importlib

    refine = importlib.import_module("spline.analysis.crossings.refine")  # not the function
    curves = list(scribbles(30, seed=13))
    seg, offsets, closed, tol, size = _set_of(curves)
    whole = search_set(seg, offsets, closed, tol, size)
    monkeypatch.setattr(refine, "BLOCK", 7)
    blocks = search_set(seg, offsets, closed, tol, size)
    assert len(whole.point) > 20
    for a, b in zip(whole, blocks, strict=True):
        assert np.array_equal(a, b)


def test_a_curve_far_from_the_origin_is_searched_from_its_own_first_point():
    # a walk near 1e7 with a near-duplicate point, beside a unit square: each curve's
    # flattening is taken relative to its own first point, so rounding at 1e7 decides
    # nothing (taken from another curve's, the set missed the walk's crossing)
    walk = [[10000001.02189424, 10000000.276867876], [9999999.977912698, 10000001.684569785],
            [9999998.842364866, 10000002.821028147], [9999998.842468366, 10000002.820958812],
            [9999998.79153901, 10000003.3921654], [9999998.297236495, 10000003.528867032],
            [9999997.720259853, 10000004.02276063], [9999997.964137785, 10000004.414292319],
            [9999997.057813687, 10000004.700629406],
            [9999997.056240415, 10000005.250071313]]  # fmt: skip
    square = spline.build([[0, 0], [1, 0], [1, 1], [0, 1]], closed=True)
    b = spline.build(walk)
    alone = report(b)
    assert len(alone.self_intersections) == 1
    together = reports([square, b])[1]
    assert together.self_intersections == alone.self_intersections
    assert together.overlap == alone.overlap
