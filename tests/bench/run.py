"""The performance benchmark of issue 6: ``cardinal`` against its peers, as ratios.

Run ``python tests/bench/run.py`` (``make bench``; about 4 minutes on 2 idle
cores, 7 on busy ones) or ``--quick`` (under a minute: sizes up to 1e5, fewer
repeats, a 100-file batch; the targets are then judged at 1e5).  ``--folder
DIR`` keeps inputs, outputs and results in DIR instead of ``build/bench`` (in a
shared checkout, someone's ``make clean`` would otherwise delete them mid-run).
Nothing here is collected by pytest: absolute times on a shared machine mean
little, so the targets are ratios against peers run in the same session, and
no test asserts a time.

Setup (``bench_setup``): installs d3-shape into ``tests/bench/node_modules``
with ``npm ci`` (``package.json`` + ``package-lock.json`` here) and scipy and
splines with pip when they are not importable; writes the inputs once under
``build/bench/`` with fixed seeds: closed and open star-shaped contours of 1e3,
1e4, 1e5 and 1e6 points with unequal chords (larger side about 24, so the
default precision is 3 decimals, the same as d3's default ``digits``), and
1000 small closed curves of 50 points.

Method: whole processes are timed from spawn to exit by a tiny launcher with
``os.wait4``, whose ``rusage`` gives that child's own peak RSS; runs of ours and of the peer
alternate after one warm-up round, and the table shows medians (3 repeats at
1e6, up to 11 for small inputs).  Library calls run in a fresh process per
input (``bench_library``): medians of interleaved repeats, peak memory of one
extra call under ``tracemalloc``.  Everything runs in this environment as it
is; at numpy import OpenBLAS starts a thread per core unless
``OPENBLAS_NUM_THREADS`` is set, and the CLI sets it to 1 for itself (the
``python -c`` start-up peers are shown both ways).

The table: workload, n, our median, the peer, the peer's median, ratio (ours
/ peer, so every target is an upper bound), target, pass/MISS, and the peak
memory (MB) of both.  Rows, with the issue's targets:

- ``svg vs d3-shape``: ``cardinal svg --closed`` against ``node d3_svg.mjs``
  (same CSV, ``d3.line().curve(d3.curveCatmullRomClosed.alpha(0))``, same
  y-flip), whole processes; target <= 0.4 at 1e6, the other sizes context;
- ``path`` / ``svg`` start-up on 1e3 points against ``python -c "import numpy,
  click"`` (``, svgwrite`` for svg); target <= 1.25;
- ``svg --out-dir`` over 1000 small files in one process against 1000
  separate invocations (100 timed and scaled by 10: their median times
  1000); target <= 0.05 (20x faster);
- ``library build``: ``spline.build`` (natural) against ``B @ P``, the
  ``(16, 4) @ (4, 2k)`` Bernstein matrix product evaluating 16 points per
  segment of the same curve; target <= 2 at the largest size;
- ``library sample``: ``spline.sample.per_segment(segments, 16)`` against
  ``B @ P`` (target <= 2: at least half its rate), scipy's
  ``CubicHermiteSpline`` evaluation on the same tangents (target <= 0.2: 5x
  faster), ``splines.CatmullRom`` (where it finishes in seconds: 1e3 and 1e4)
  and the memory-fill rate of an output of the same size (context);
- ``sample CSV``: ``cardinal sample --per-segment 16`` to a CSV file, whole
  process, against the time that 15 million numbers per second allows;
  target <= 1;
- ``check vs svg``: ``cardinal check`` against ``cardinal svg`` on the same
  file; target <= 2;
- ``peak memory svg``: of ``cardinal svg`` on 1e6 points against d3's;
  target at most 400 MB and below d3's;
- ``simplify``: points kept against Douglas-Peucker at the same tolerance
  (fewer on a GPS-like trace, at most 1.25 times on a walk and a coastline),
  and ``path --simplify`` on 1e5 points against ``path`` (<= 20), see
  ``bench_simplify``;
- the crossing search (``bench_crossings``): ``check`` against ``svg`` on a
  noisy circle of 1e5 and 1e6 points (target <= 4, at most 300 MB and
  1.5 GB) and on a line traced back and forth 10,000 times (<= 10, 300 MB),
  and ``check --keep-simple`` on a 20,000-point coastline against one
  ``check`` (<= 5);
- collections (``bench_collections``): 10,000 GeoJSON LineStrings of 20
  points, ``path`` and ``svg`` against d3-shape (<= 0.5), ``sample --format
  geojson`` against catsmoothing (<= 0.2), ``check`` against ``path`` (<= 3),
  each against one curve of the same points (<= 1.5 per point, memory too),
  and 100,000 features against 10,000 (<= 11);
- the number parser (``bench_numtext``): on a million rows written with
  ``%.18e`` against ``np.loadtxt`` (<= 0.5), on fixed point against
  ``np.fromstring`` (<= 0.67).

Output: the table on stdout, and ``build/bench/results.json`` (every run's
numbers and the machine) and ``build/bench/results.md`` (for the README).
The exit code is 0 even when a target is missed: the table says so.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import shutil
import sys
import time
from pathlib import Path

from bench_collections import collection_rows
from bench_crossings import check_rows
from bench_numtext import numtext_rows
from bench_setup import DEFAULT_FOLDER, ensure_inputs, ensure_peers, folder, machine, use_folder
from bench_simplify import simplify_rows
from bench_table import Row, text_table, write_results
from bench_workloads import (
    batch,
    check_vs_svg,
    label,
    library,
    library_rows,
    sample_csv,
    startup,
    svg_vs_d3,
)


def say(text: str) -> None:
    print(f"bench: {text}", file=sys.stderr, flush=True)


def repeats(n: int, quick: bool, library_call: bool = False) -> int:
    if quick:
        return 5 if library_call else 3
    table = {3: 11, 4: 7, 5: 5, 6: 3} if not library_call else {3: 21, 4: 11, 5: 7, 6: 3}
    return table[round(math.log10(n))]


def main() -> None:
    parser = argparse.ArgumentParser(description="cardinal's benchmark (see the docstring)")
    parser.add_argument("--quick", action="store_true", help="a ~1 minute subset, up to 1e5")
    parser.add_argument(
        "--folder",
        type=Path,
        default=DEFAULT_FOLDER,
        help="inputs, outputs and results (default build/bench; elsewhere, `make clean` "
        "by someone else in the checkout cannot delete them mid-run)",
    )
    args = parser.parse_args()
    quick = args.quick
    use_folder(args.folder)
    started = time.perf_counter()
    sizes: list[int] = [10**3, 10**4, 10**5] if quick else [10**3, 10**4, 10**5, 10**6]
    count, separate = (100, 10) if quick else (1000, 100)
    largest = sizes[-1]
    ensure_peers()
    load_before = " ".join(f"{x:.2f}" for x in os.getloadavg())
    say(f"inputs (written once) in {folder()}")
    ensure_inputs(sizes, count)
    shutil.rmtree(folder() / "out", ignore_errors=True)
    rows: list[Row] = []
    for n in sizes:
        say(f"svg vs d3-shape, n = {label(n)}")
        rows += svg_vs_d3(n, repeats(n, quick), largest)
    say("start-up")
    rows += startup(repeats(1000, quick))
    say(f"batch of {count} files")
    rows += batch(count, separate, 3)
    for n in sizes:
        say(f"library, n = {label(n)}")
        slow = (1 if quick else 2) if n <= (10**3 if quick else 10**4) else 0
        rows += library_rows(n, library(n, True, repeats(n, quick, True), slow), largest)
    open_lib = library(largest, False, repeats(largest, quick, True), 0)
    rows += library_rows(largest, open_lib, largest, closed=False)
    say(f"sample CSV and check, n = {label(largest)}")
    rows += sample_csv(largest, repeats(largest, quick))
    rows += check_vs_svg(largest, repeats(largest, quick))
    say("simplify: points kept against Douglas-Peucker, time against path")
    rows += simplify_rows(3)
    say("the number parser: its wide path against np.loadtxt, against np.fromstring")
    rows += numtext_rows(3 if quick else 5)
    say("collections: 10,000 GeoJSON LineStrings against d3-shape, catsmoothing, one curve")
    rows += collection_rows(3 if quick else 5, 1, scale=not quick)
    say("crossing search: check vs svg, keep-simple vs check")
    rows += check_rows([10**5] if quick else [10**5, 10**6], 3)
    about = machine()
    about["load average"] = f"{load_before} at the start, {about['load average']} at the end"
    mode = "quick" if quick else "full"
    write_results(rows, about, mode, folder())
    print(text_table(rows))
    print(f"\nmachine: {json.dumps(about)}")
    took = time.perf_counter() - started
    print(f"{mode} run in {took:.0f} s; results in {folder()}/results.json and results.md")


if __name__ == "__main__":
    main()
