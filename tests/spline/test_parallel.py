"""Blocks in threads (spline/parallel.py): the same bits as one thread, any block order."""

from __future__ import annotations

import numpy as np
import pytest

import spline
from spline import parallel, sample
from spline.builder import blocks
from spline.builder import tangents as tangent_module
from spline.sample import per_segment


def _curve_arrays(c: spline.Curve) -> list[np.ndarray]:
    return [c.segments, c.apex, c.quadratic, c.directions, c.case, c.kind, c.natural, c.xy]


@pytest.mark.parametrize("closed", [False, True])
@pytest.mark.parametrize("tangents", ["catmull-rom", "centripetal", "bisector"])
def test_threads_give_the_serial_bits(monkeypatch, closed, tangents):
    rng = np.random.default_rng(3)
    # 40 small blocks: enough for the pool, with a short last block
    monkeypatch.setattr(blocks, "BLOCK", 97)
    monkeypatch.setattr(sample, "ROWS", 31)
    monkeypatch.setattr(sample, "TASK", 93)
    monkeypatch.setattr(tangent_module, "PART", 50)
    p = np.cumsum(rng.normal(size=(97 * 40 + 13, 2)), axis=0)
    monkeypatch.setattr(parallel, "THREADS", 1)
    serial = spline.build(p, closed=closed, tangents=tangents)
    line_serial = per_segment(serial.segments, 5).points
    monkeypatch.setattr(parallel, "THREADS", 3)
    threaded = spline.build(p, closed=closed, tangents=tangents)
    for a, b in zip(_curve_arrays(serial), _curve_arrays(threaded), strict=True):
        assert np.array_equal(a, b, equal_nan=True)
    assert np.array_equal(per_segment(threaded.segments, 5).points, line_serial)


def test_each_block_runs_every_start_once(monkeypatch):
    monkeypatch.setattr(parallel, "THREADS", 4)
    seen: list[int] = []
    parallel.each_block(seen.append, range(0, 1000, 7))
    assert sorted(seen) == list(range(0, 1000, 7))


def test_a_failing_block_raises_in_the_caller(monkeypatch):
    monkeypatch.setattr(parallel, "THREADS", 2)

    def task(lo: int) -> None:
        if lo == 30:
            raise ValueError("block 30")

    with pytest.raises(ValueError, match="block 30"):
        parallel.each_block(task, range(0, 100, 10))


def test_the_report_is_the_same_in_threads(monkeypatch):
    from spline import report

    t = np.linspace(0, 2 * np.pi, 400, endpoint=False)
    p = np.c_[np.cos(3 * t), np.sin(2 * t)]  # a Lissajous figure: crossings, inflections
    c = spline.build(p, closed=True)
    monkeypatch.setattr(report, "THREADED", 1)
    monkeypatch.setattr(parallel, "THREADS", 1)
    serial = report.report(c).as_dict()
    monkeypatch.setattr(parallel, "THREADS", 2)
    threaded = report.report(c).as_dict()
    assert serial["self_intersections"] and serial["inflections"]
    assert threaded == serial


def test_concurrently_keeps_the_order_and_raises(monkeypatch):
    monkeypatch.setattr(parallel, "THREADS", 2)
    assert parallel.concurrently([lambda: 1, lambda: 2, lambda: 3]) == [1, 2, 3]

    def bad() -> None:
        raise KeyError("part")

    with pytest.raises(KeyError, match="part"):
        parallel.concurrently([lambda: 1, bad])


def test_pipelined_keeps_the_order_and_stays_close_behind(monkeypatch):
    import threading
    import time

    monkeypatch.setattr(parallel, "THREADS", 2)
    made, lock = [0], threading.Lock()

    def items():
        for n in range(40):
            with lock:
                made[0] += 1
            yield n

    def work(k: int) -> int:
        time.sleep(0.002 * (k % 3 == 0))  # earlier items finishing later now and then
        return k * k

    seen = []
    for n, result in enumerate(parallel.pipelined(items(), work)):
        assert result == n * n  # in the items' order, not the order they finish in
        # the items made run at most THREADS ahead of those handed back
        assert made[0] <= n + parallel.THREADS
        seen.append(result)
    assert len(seen) == 40


def test_pipelined_raises_in_the_caller(monkeypatch):
    monkeypatch.setattr(parallel, "THREADS", 2)

    def work(k: int) -> int:
        if k == 5:
            raise ValueError("item 5")
        return k

    with pytest.raises(ValueError, match="item 5"):
        list(parallel.pipelined(range(10), work))


@pytest.mark.parametrize("slab", [1 << 17, 300])
def test_the_crossing_search_is_the_same_in_threads(monkeypatch, slab):
    # many small batches of pairs, halved while the next ones are found: one tree, or slabs
    from spline import analysis

    search = analysis.crossings
    monkeypatch.setattr(search, "_ASK", 64)
    monkeypatch.setattr(search, "_SLAB", slab)
    rng = np.random.default_rng(5)
    c = spline.build(np.cumsum(rng.normal(size=(300, 2)), axis=0))
    size = float(np.hypot(*np.ptp(c.segments.reshape(-1, 2), axis=0)))
    monkeypatch.setattr(parallel, "THREADS", 1)
    serial = search.self_intersections(c.segments, False, 1e-6 * size, size)
    monkeypatch.setattr(parallel, "THREADS", 2)
    threaded = search.self_intersections(c.segments, False, 1e-6 * size, size)
    assert len(serial.point) > 20
    for a, b in zip(serial, threaded, strict=True):
        assert np.array_equal(a, b)
