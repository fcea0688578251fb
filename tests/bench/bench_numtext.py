"""The number parser's rows: what justifies ``cli/numtext/parser.py`` and its wide path.

Inputs (made here, fixed seed): a million ``x,y`` rows of a random walk,
written two ways, as fixed point with 3 decimals (what ``cardinal sample``
writes) and as ``%.18e`` (what ``np.savetxt`` writes by default: exponents and
19 significant digits, the fields of ``cli/numtext/exponents.py`` and
``cli/numtext/powers.py``).  The calls run in this process, interleaved, and
the rows show medians; every parse is checked to give the same array first.

- ``parse %.18e``: :func:`cli.numtext.parser.parse` (its wide path) against
  ``np.loadtxt`` on the same bytes, which is what the CSV reader falls back
  to for what the parser refuses (so, without the wide path, what such a
  file costs); target <= 0.5.
- ``parse fixed point``: the parser against ``np.fromstring`` of the body
  with its newlines turned into commas (the simplest numpy parser, correctly
  rounded by ``strtod``); target <= 0.67: the parser stays only while it is
  at least 1.5 times faster.
"""

from __future__ import annotations

import statistics
import time
from collections.abc import Callable
from typing import Any

import numpy as np
from bench_table import Row

ROWS = 10**6


def _data() -> tuple[bytes, bytes]:
    rng = np.random.default_rng(5)
    p = np.cumsum(rng.normal(size=(ROWS, 2)), axis=0)
    fixed = "".join(f"{x:.3f},{y:.3f}\n" for x, y in p.tolist()).encode()
    wide = "".join(f"{x:.18e},{y:.18e}\n" for x, y in p.tolist()).encode()
    return fixed, wide


def _medians(a: Callable[[], Any], b: Callable[[], Any], repeats: int) -> tuple[list[float], ...]:
    ta: list[float] = []
    tb: list[float] = []
    for _ in range(repeats):
        for f, out in ((a, ta), (b, tb)):
            start = time.perf_counter()
            f()
            out.append(time.perf_counter() - start)
    return ta, tb


def _row(workload: str, ours: list[float], peer: str, theirs: list[float], target: float) -> Row:
    return Row(workload, "1e6", statistics.median(ours), peer, statistics.median(theirs), target,
               ours_runs=ours, peer_runs=theirs)  # fmt: skip


def numtext_rows(repeats: int) -> list[Row]:
    """The parser against ``np.loadtxt`` (``%.18e``) and ``np.fromstring`` (fixed point)."""
    from cli.numtext.parser import parse

    fixed, wide = _data()
    to_commas = bytes.maketrans(b"\n", b",")

    def ours_wide() -> Any:
        return parse(wide, 0, ",", 2)

    def loadtxt() -> Any:
        return np.loadtxt(wide.splitlines(), delimiter=",")

    def ours_fixed() -> Any:
        return parse(fixed, 0, ",", 2)

    def fromstring() -> Any:
        return np.fromstring(fixed.translate(to_commas), sep=",").reshape(-1, 2)

    for ours, peer in ((ours_wide, loadtxt), (ours_fixed, fromstring)):
        got, want = ours(), peer()
        if got is None or not np.array_equal(got, want):
            raise SystemExit(f"bench: {ours.__name__} and {peer.__name__} disagree")
    rows = []
    a, b = _medians(ours_wide, loadtxt, repeats)
    rows.append(_row("parse %.18e (np.savetxt) CSV", a, "np.loadtxt", b, 0.5))
    a, b = _medians(ours_fixed, fromstring, repeats)
    rows.append(_row("parse fixed-point CSV", a, "np.fromstring", b, 0.67))
    return rows
