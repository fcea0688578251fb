"""``--simplify``'s rows: kept points against Douglas-Peucker's, and time against ``path``.

Inputs (fixed seeds, written once into the bench folder): a GPS-like trace (a
smooth path 2 km long with normal noise of 1 m, tolerance 5 m: the noise
stays below it), a random walk (unit steps, tolerance 2) and a closed
coastline-like curve (radius ``1000 (1 + 0.05 sin 7a)`` with a random-walk
wobble, tolerance 1), each of 20,000 points; and the GPS-like trace at 1e5
points for the time row.  Counts are deterministic: the ratio is ours over
shapely's ``simplify`` (Douglas-Peucker) at the same tolerance, the target
< 1 on the GPS trace (a curve should need fewer points than a polyline) and
<= 1.25 on the walk and the coastline (detail at every scale).  The time
row is whole processes, ``path --simplify`` against ``path`` on the same
file, target <= 20.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from bench_setup import folder, out_folder
from bench_table import Row
from bench_timing import alternate, cardinal, process


def _trace(n: int, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    t = np.linspace(0, 1, n)
    path = np.c_[2000 * t + 300 * np.sin(7 * t), 800 * np.sin(3 * t) + 200 * np.cos(11 * t)]
    out: np.ndarray = path + rng.normal(0, 1.0, path.shape)
    return out


def inputs() -> dict[str, tuple[Path, float, bool, np.ndarray]]:
    """name -> (file, tolerance, closed, points)."""
    rng = np.random.default_rng(12)
    walk = np.cumsum(rng.normal(0, 1, (20_000, 2)), axis=0)
    a = np.sort(rng.uniform(0, 2 * np.pi, 20_000))
    wobble = np.cumsum(rng.normal(0, 0.2, a.size)) / 1000
    coast = np.c_[np.cos(a), np.sin(a)] * (1000 * (1 + 0.05 * np.sin(7 * a) + wobble))[:, None]
    sets = {
        "gps": (_trace(20_000, 11), 5.0, False),
        "walk": (walk, 2.0, False),
        "coast": (coast, 1.0, True),
        "gps-1e5": (_trace(100_000, 13), 5.0, False),
    }
    out = {}
    for name, (points, tol, closed) in sets.items():
        path = folder() / f"simplify-{name}.csv"
        if not path.exists():
            np.savetxt(path, points, delimiter=",", header="x,y", comments="", fmt="%.3f")
        out[name] = (path, tol, closed, np.loadtxt(path, delimiter=",", skiprows=1))
    return out


def _counts(points: np.ndarray, tol: float, closed: bool) -> tuple[int, int]:
    import shapely

    from spline.simplify import simplify

    ours = len(simplify(points, tol, closed=closed).kept)
    geom = shapely.LinearRing(points) if closed else shapely.LineString(points)
    theirs = len(
        shapely.get_coordinates(shapely.simplify(geom, tol, preserve_topology=False))
    ) - int(closed)
    return ours, theirs


def simplify_rows(repeats: int) -> list[Row]:
    """Kept points against Douglas-Peucker's; the time of 1e5 points against ``path``."""
    rows = []
    sets = inputs()
    targets = {"gps": 0.999, "walk": 1.25, "coast": 1.25}
    for name, target in targets.items():
        _, tol, closed, points = sets[name]
        ours, theirs = _counts(points, tol, closed)
        rows.append(
            Row(
                f"simplify {name} (points kept)",
                "2e4",
                float(ours),
                "Douglas-Peucker",
                float(theirs),
                target,
                unit="points",
                target_text="< 1" if name == "gps" else "",
                note=f"tolerance {tol:g}",
            )
        )
    src, tol, _, _ = sets["gps-1e5"]
    jobs = [
        process(cardinal("path", "-q", "--simplify", str(tol), src, "-o", out_folder() / "s.txt")),
        process(cardinal("path", "-q", src, "-o", out_folder() / "p.txt")),
    ]
    ours_t, peer_t = alternate(jobs, repeats)
    rows.append(
        Row(
            "path --simplify",
            "1e5",
            ours_t.median,
            "cardinal path",
            peer_t.median,
            20.0,
            ours_t.peak,
            peer_t.peak,
            ours_runs=ours_t.seconds,
            peer_runs=peer_t.seconds,
        )
    )
    return rows
