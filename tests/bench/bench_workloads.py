"""The benchmark's workloads: each runs ours and its peer and returns table rows.

Notation: ``n`` points of the input, ``k`` segments, ``B @ P`` the numpy
matrix-product evaluation of 16 points per segment (see ``bench_library``).
Targets apply at the run's largest size (1e6, or 1e5 with ``--quick``); the
other sizes are context.
"""

from __future__ import annotations

import json
import math
import statistics
import subprocess
import sys
from pathlib import Path

from bench_setup import BENCH, curve_file, out_folder, small_files
from bench_table import Row
from bench_timing import (
    HEAVY,
    Runs,
    alternate,
    cardinal,
    env_with,
    heavy_imports,
    process,
    run_once,
)

NUMBER_RATE = 15e6  # numbers per second that `cardinal sample` must write


def label(n: int) -> str:
    return f"1e{round(math.log10(n))}"


def svg_vs_d3(n: int, repeats: int, largest: int) -> list[Row]:
    """Whole-process ``cardinal svg`` against the d3-shape script, same file."""
    src = curve_file(n, True)
    ours_svg, d3_svg = out_folder() / f"ours-{n}.svg", out_folder() / f"d3-{n}.svg"
    jobs = [
        process(cardinal("svg", "--closed", "-q", src, "-o", ours_svg)),
        process(["node", BENCH / "d3_svg.mjs", src, d3_svg]),
    ]
    ours, peer = alternate(jobs, repeats)
    counts = [_segments(ours_svg), _segments(d3_svg)]
    note = "" if counts == [n, n] else f"segments written: ours {counts[0]}, d3 {counts[1]}"
    rows = [_row("svg vs d3-shape", label(n), ours, "d3-shape", peer, _at(n, largest, 0.4), note)]
    if n == largest:
        memory = Row("peak memory svg", label(n), ours.peak, "d3-shape", peer.peak, 1.0, unit="MB")
        memory.extra_ok, memory.target_text = ours.peak <= 400, "<= 400 MB, < d3"
        rows.append(memory)
    return rows


def _segments(svg: Path) -> int:
    return _count(svg, b"C") + _count(svg, b"Q")


def _count(path: Path, byte: bytes) -> int:
    """Occurrences of one byte, read in chunks (outputs reach hundreds of MB)."""
    total = 0
    with open(path, "rb") as data:
        while chunk := data.read(1 << 24):
            total += chunk.count(byte)
    return total


def startup(repeats: int) -> list[Row]:
    """``path`` and ``svg`` on 1e3 points against importing what they need."""
    src = curve_file(1000, True)
    one = env_with(OPENBLAS_NUM_THREADS="1")
    base, with_svg = "import numpy, click", "import numpy, click, svgwrite"
    jobs = [
        process(cardinal("path", "--closed", src, "-o", out_folder() / "startup.txt")),
        process(cardinal("svg", "--closed", src, "-o", out_folder() / "startup.svg")),
        process([sys.executable, "-c", base]),
        process([sys.executable, "-c", with_svg]),
        process([sys.executable, "-c", base], one),
        process([sys.executable, "-c", with_svg], one),
    ]
    path, svg, b, bs, b1, bs1 = alternate(jobs, repeats)
    one_name = "the same, OPENBLAS_NUM_THREADS=1"
    return [
        _row("path start-up", "1e3", path, f'python -c "{base}"', b, 1.25, _imports("path", src)),
        _row("svg start-up", "1e3", svg, f'python -c "{with_svg}"', bs, 1.25, _imports("svg", src)),
        _row("path start-up", "1e3", path, one_name, b1, None),
        _row("svg start-up", "1e3", svg, one_name, bs1, None),
    ]


def _imports(command: str, src: Path) -> str:
    found = heavy_imports([command, "--closed", src, "-o", out_folder() / f"imports.{command}"])
    return f"heavy modules imported: {', '.join(found) or 'none'} (of {', '.join(HEAVY)})"


def _row(
    workload: str,
    n: str,
    ours: Runs,
    peer_name: str,
    peer: Runs,
    target: float | None,
    note: str = "",
) -> Row:
    return Row(
        workload,
        n,
        ours.median,
        peer_name,
        peer.median,
        target,
        ours.peak,
        peer.peak,
        note=note,
        ours_runs=ours.seconds,
        peer_runs=peer.seconds,
    )


def batch(count: int, separate: int, repeats: int) -> list[Row]:
    """One ``svg --out-dir`` over ``count`` files against separate invocations."""
    files = small_files(count)
    folder = out_folder() / "batch"
    folder.mkdir(parents=True, exist_ok=True)
    single = out_folder() / "single.svg"
    (ours,) = alternate(
        [process(cardinal("svg", "--closed", "--out-dir", folder, *files))], repeats
    )
    run_once(cardinal("svg", "--closed", files[0], "-o", single))
    each = [run_once(cardinal("svg", "--closed", f, "-o", single)) for f in files[:separate]]
    peer = Runs([statistics.median(s for s, _ in each) * count], [max(m for _, m in each)])
    written = len(list(folder.glob("*.svg")))
    note = (
        f"{separate} separate invocations timed, median x {count}; "
        f"{written} files written by the batch"
    )
    name = f"{count} separate invocations"
    return [_row("svg --out-dir batch", f"{count} files", ours, name, peer, 0.05, note)]


def library(n: int, closed: bool, repeats: int, slow: int) -> dict[str, Runs]:
    """The library workloads of one input, in a fresh process."""
    argv = [sys.executable, BENCH / "bench_library.py", curve_file(n, closed), repeats, slow]
    done = subprocess.run([str(a) for a in argv], capture_output=True, text=True)
    if done.returncode != 0:
        raise RuntimeError(f"bench_library {n}: {done.stderr[-2000:]}")
    found = json.loads(done.stdout)
    return {
        name: Runs(item["seconds"], [] if item["peak_mb"] is None else [item["peak_mb"]])
        for name, item in found.items()
    }


LIBRARY_ROWS = (  # (workload, ours, peer's name, peer, target at the largest size)
    ("library build (natural)", "build", "numpy B @ P", "matmul", 2.0),
    ("library sample 16/seg", "sample", "numpy B @ P", "matmul", 2.0),
    ("library sample 16/seg", "sample", "scipy CubicHermiteSpline", "scipy", 0.2),
    ("library sample 16/seg", "sample", "splines.CatmullRom", "splines", None),
    ("library sample 16/seg", "sample", "memory fill, same size", "fill", None),
)


def library_rows(n: int, lib: dict[str, Runs], largest: int, closed: bool = True) -> list[Row]:
    """Build and sample rows of one input (open inputs: build only)."""
    rows = []
    for workload, ours, name, peer, target in LIBRARY_ROWS:
        if ours in lib and peer in lib and (peer != "fill" or n == largest):
            what = workload if closed else workload + ", open"
            rows.append(_row(what, label(n), lib[ours], name, lib[peer], _at(n, largest, target)))
    return rows


def _at(n: int, largest: int, target: float | None) -> float | None:
    return target if n == largest else None


def sample_csv(n: int, repeats: int) -> list[Row]:
    """``cardinal sample`` to CSV against 15 million numbers per second."""
    src, dst = curve_file(n, True), out_folder() / "sample.csv"
    argv = cardinal("sample", "--closed", "-q", src, "--per-segment", 16, "-o", dst)
    (ours,) = alternate([process(argv)], repeats)
    lines = _count(dst, b"\n")
    dst.unlink()
    numbers = 2 * (16 * n + 1)
    budget = Runs([numbers / NUMBER_RATE], [])
    note = (
        f"{numbers / 1e6:.3g}M numbers in {lines} lines, "
        f"{numbers / ours.median / 1e6:.3g}M numbers/s whole process"
    )
    return [_row("sample CSV 16/seg", label(n), ours, "15M numbers/s", budget, 1.0, note)]


def check_vs_svg(n: int, repeats: int) -> list[Row]:
    """``cardinal check`` against ``cardinal svg`` on the same file."""
    src = curve_file(n, True)
    jobs = [
        process(cardinal("check", "--closed", "-q", src, "-o", out_folder() / "check.txt")),
        process(cardinal("svg", "--closed", "-q", src, "-o", out_folder() / "check.svg")),
    ]
    ours, peer = alternate(jobs, repeats)
    return [_row("check vs svg", label(n), ours, "cardinal svg", peer, 2.0)]
