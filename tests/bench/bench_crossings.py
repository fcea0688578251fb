"""The crossing search's rows: ``check`` against ``svg`` on the same file, and
``check --keep-simple`` against one ``check``; whole processes, peak memory.

Notation: ``n`` points, ``a`` polar angle, ``N(0, 1)`` a standard normal draw.

Inputs (written once, fixed seeds, next to the other inputs):

- ``noisy-n.csv``: a closed curve of radius ``1000 (1 + 0.05 sin 7a + 0.01
  N(0, 1))`` at sorted uniform random angles (about 0.4 crossings a point);
- ``back-10000.csv``: ``0,0`` / ``1,0`` repeated, a line traced 9,999 times
  (an overlap: ``simple`` false);
- ``coast-20000.csv``: the benchmark's star-shaped contour with a spike at 5%
  of its points (outwards by 2 to 10%): a simple polygon whose curve crosses
  itself, the ``--keep-simple`` workload.

Targets: ``check`` at most 4x ``svg`` on the noisy curve (peak at most 300 MB
at 1e5 and 1.5 GB at 1e6), at most 10x and 300 MB on the back-and-forth line,
``--keep-simple`` at most 5x one ``check``.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from bench_setup import contour, folder, out_folder, write_csv
from bench_table import Row
from bench_timing import alternate, cardinal, process

SEED = 11


def noisy(n: int) -> np.ndarray:
    rng = np.random.default_rng(SEED + n)
    a = np.sort(rng.uniform(0.0, 2.0 * np.pi, n))
    r = 1000.0 * (1.0 + 0.05 * np.sin(7.0 * a) + 0.01 * rng.standard_normal(n))
    return np.column_stack([r * np.cos(a), r * np.sin(a)])


def coast(n: int) -> np.ndarray:
    p = contour(n, SEED, True)
    rng = np.random.default_rng(SEED)
    spike = rng.random(n) < 0.05
    p[spike] *= rng.uniform(1.02, 1.1, int(spike.sum()))[:, None]
    return p


def _input(name: str, make: object) -> Path:
    path = folder() / f"{name}.csv"
    if not path.exists():
        write_csv(path, make())  # type: ignore[operator]
    return path


def _row(workload: str, n: str, ours, peer_name: str, peer, target: float, mb: float) -> Row:
    row = Row(workload, n, ours.median, peer_name, peer.median, target, ours.peak, peer.peak,
              ours_runs=ours.seconds, peer_runs=peer.seconds)  # fmt: skip
    row.extra_ok, row.target_text = ours.peak <= mb, f"<= {target:g}, <= {mb:g} MB"
    return row


def check_rows(sizes: list[int], repeats: int) -> list[Row]:
    """``check`` vs ``svg`` (noisy curves, the back-and-forth line); keep-simple vs check."""
    rows = []
    out = out_folder()
    for n in sizes:
        src = _input(f"noisy-{n}", lambda n=n: noisy(n))
        check = cardinal("check", "--closed", "-q", src, "-o", out / "noisy.txt")
        svg = cardinal("svg", "--closed", "-q", src, "-o", out / "noisy.svg")
        jobs = [process(check), process(svg)]
        big = n >= 10**6  # one untimed warm-up is not worth its minutes there
        ours, peer = alternate(jobs, 1 if big else repeats, warm=not big)
        mb = 300.0 if n < 10**6 else 1500.0
        rows.append(_row("check noisy circle", f"1e{round(np.log10(n))}", ours, "cardinal svg",
                         peer, 4.0, mb))  # fmt: skip
    back = _input("back-10000", lambda: np.array([[0.0, 0.0], [1.0, 0.0]] * 5000))
    jobs = [process(cardinal("check", "-q", back, "-o", out / "back.txt")),
            process(cardinal("svg", "-q", back, "-o", out / "back.svg"))]  # fmt: skip
    ours, peer = alternate(jobs, repeats)
    rows.append(_row("check back and forth", "1e4", ours, "cardinal svg", peer, 10.0, 300.0))
    src = _input("coast-20000", lambda: coast(20000))
    jobs = [process(cardinal("check", "--closed", "-q", "--keep-simple", src, "-o", out / "k.txt")),
            process(cardinal("check", "--closed", "-q", src, "-o", out / "c.txt"))]  # fmt: skip
    ours, peer = alternate(jobs, repeats)
    rows.append(_row("check --keep-simple", "2e4", ours, "one check", peer, 5.0, 1500.0))
    return rows
