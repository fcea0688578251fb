"""Library workloads, run in a fresh process per input: ``python bench_library.py CSV REPEATS``.

Notation: ``p`` points ``(n, 2)``, ``k`` segments, ``B`` the ``(16, 4)`` cubic
Bernstein matrix at ``s = j/16``, ``P`` the ``(4, 2k)`` control points (row
``i`` holds every segment's ``i``-th control point).  Prints one JSON object:
per task the wall times of every repeat (s) and the peak of one extra call
under ``tracemalloc`` (MB, the call's own allocations; numpy reports its
buffers to tracemalloc).  Tasks (closed inputs: all; open: all but
``sample``):

- ``build``: ``spline.build(p, closed=...)`` (natural bias, defaults);
- ``matmul``: ``B @ P``, 16 points per segment, ``P`` laid out beforehand (the
  practical limit of evaluation);
- ``sample``: ``spline.sample.per_segment(segments, 16)``;
- ``fill``: ``np.empty((16 k + 1, 2)).fill(1.0)``, the memory-fill rate of an
  output of the same size (the physical limit; shown for closed inputs);
- ``scipy``: evaluation of a built ``scipy.interpolate.CubicHermiteSpline`` on
  knots ``0..k`` at ``16 k + 1`` parameters.  The tangent at knot ``i`` is
  ``3 (c1 - p0)`` of segment ``i`` (the last knot: ``3 (p1 - c2)`` of the last
  segment): scipy takes one tangent per knot, so where our incoming and
  outgoing magnitudes differ its curve differs, but the work is the same;
- ``splines`` (a third argument ``R > 0``: ``R`` repeats, no warm-up, not
  traced, since it is slow pure Python): ``splines.CatmullRom(p, alpha=0,
  endconditions='closed').evaluate`` at ``16 n`` parameters; checked equal to
  ours with ``bias='none', tension=1`` (uniform Catmull-Rom).
"""

from __future__ import annotations

import json
import sys
import time
import tracemalloc
from collections.abc import Callable
from typing import Any

import numpy as np

PER_SEGMENT = 16


def _bernstein(s: np.ndarray) -> np.ndarray:
    u = 1.0 - s
    return np.stack([u**3, 3 * u * u * s, 3 * u * s * s, s**3], axis=1)


def _tasks(p: np.ndarray, closed: bool) -> dict[str, Callable[[], Any]]:
    import spline
    from spline.sample import per_segment

    seg = spline.build(p, closed=closed).segments
    k = len(seg)
    basis = _bernstein(np.arange(PER_SEGMENT) / PER_SEGMENT)
    control = np.ascontiguousarray(seg.transpose(1, 0, 2).reshape(4, 2 * k))
    # the order within a round: OpenBLAS's threads keep spinning for a while
    # after the matrix product returns and slow whatever runs next, and the
    # fill's large free makes the next large allocation fault its pages in
    # again; so both peers come last, and each of ours follows a peer or ours
    ours = per_segment(seg, PER_SEGMENT).points[:-1].reshape(k, PER_SEGMENT, 2)
    peer = (basis @ control).reshape(PER_SEGMENT, k, 2).transpose(1, 0, 2)
    _same("matmul", ours, peer, p)
    tasks: dict[str, Callable[[], Any]] = {"scipy": _scipy(seg, p)}
    tasks["build"] = lambda: spline.build(p, closed=closed)
    if closed:
        tasks["sample"] = lambda: per_segment(seg, PER_SEGMENT)
    tasks["matmul"] = lambda: basis @ control
    tasks["fill"] = lambda: np.empty((PER_SEGMENT * k + 1, 2)).fill(1.0)
    return tasks


def _same(name: str, ours: np.ndarray, peer: np.ndarray, p: np.ndarray) -> None:
    """The peer must compute the same points, or the comparison means nothing."""
    worst = float(np.abs(ours - peer).max())
    if not worst <= 1e-9 * float(np.ptp(p)):
        raise SystemExit(f"bench: {name} differs from ours by {worst!r}")


def _scipy(seg: np.ndarray, p: np.ndarray) -> Callable[[], Any]:
    from scipy.interpolate import CubicHermiteSpline

    k = len(seg)
    knots = np.append(seg[:, 0], seg[-1:, 3], axis=0)
    slopes = np.append(3 * (seg[:, 1] - seg[:, 0]), 3 * (seg[-1:, 3] - seg[-1:, 2]), axis=0)
    curve = CubicHermiteSpline(np.arange(k + 1.0), knots, slopes)
    s = np.arange(PER_SEGMENT * k + 1) / PER_SEGMENT
    _same("scipy at the knots", curve(s[::PER_SEGMENT]), knots, p)
    return lambda: curve(s)


def _splines(p: np.ndarray) -> Callable[[], Any]:
    import splines

    import spline
    from spline.sample import per_segment

    n = len(p)
    curve = splines.CatmullRom(p, alpha=0, endconditions="closed")
    s = np.arange(PER_SEGMENT * n) / PER_SEGMENT
    uniform = spline.build(p, closed=True, bias="none", tension=1).segments
    _same("splines.CatmullRom", per_segment(uniform, PER_SEGMENT).points[:-1], curve.evaluate(s), p)
    return lambda: curve.evaluate(s)


def _timed(task: Callable[[], Any]) -> float:
    start = time.perf_counter()
    task()
    return time.perf_counter() - start


def measure(tasks: dict[str, Callable[[], Any]], repeats: int) -> dict[str, dict[str, Any]]:
    """Interleaved repeats after a warm-up round, then one traced call per task."""
    out: dict[str, dict[str, Any]] = {name: {"seconds": []} for name in tasks}
    for task in tasks.values():
        task()
    for _ in range(repeats):
        for name, task in tasks.items():
            out[name]["seconds"].append(_timed(task))
    for name, task in tasks.items():
        tracemalloc.start()
        task()
        out[name]["peak_mb"] = tracemalloc.get_traced_memory()[1] / 2**20
        tracemalloc.stop()
    return out


def main(argv: list[str]) -> None:
    path, repeats = argv[0], int(argv[1])
    p = np.loadtxt(path, delimiter=",", skiprows=1)
    closed = "closed" in path.rsplit("/", 1)[-1]
    results = measure(_tasks(p, closed), repeats)
    slow = int(argv[2]) if len(argv) > 2 else 0
    if closed and slow > 0:
        task = _splines(p)
        results["splines"] = {"seconds": [_timed(task) for _ in range(slow)], "peak_mb": None}
    print(json.dumps(results))


if __name__ == "__main__":
    main(sys.argv[1:])
