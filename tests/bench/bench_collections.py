"""The collection rows: many small curves in one GeoJSON file, against d3-shape and catsmoothing.

Inputs (made here once, fixed seed): ``lines-10k.geojson``, a FeatureCollection
of 10,000 LineStrings of 20 points (random walks, steps of about 0.05 in a
100 x 100 square, 5 decimals); ``lines-100k.geojson``, the same ten times
over; ``one-200k.geojson``, one LineString of the same 200,000 points in
all.  Whole processes, runs of ours and the peer's alternating:

- ``collection path`` and ``collection svg`` against ``node d3_geojson.mjs``
  (parse, ``d3.line().curve(curveCatmullRom.alpha(0))`` per feature, join):
  target <= 0.5;
- ``collection sample geojson`` (16 points a segment: 305 a line) against
  ``catsmoothing_peer.py`` (``smooth_linestrings``, 305 points a line):
  target <= 0.2;
- ``collection check`` against our own ``path`` on the same file: target <= 3;
- ``per point`` rows: each command on the collection against the one curve
  of the same points: target <= 1.5 (time), and peak memory <= 1.5;
- ``100k vs 10k``: ``path`` on ten times the features: target <= 11.
"""

from __future__ import annotations

import json
import sys
from collections.abc import Callable
from pathlib import Path

import numpy as np
from bench_setup import BENCH, folder, out_folder
from bench_table import Row
from bench_timing import alternate, cardinal, process
from bench_workloads import _row

LINES, POINTS = 10_000, 20


def _write(path: Path, features: list[dict]) -> None:
    path.write_text(json.dumps({"type": "FeatureCollection", "features": features}))


def inputs() -> dict[str, Path]:
    """The three GeoJSON inputs (written once)."""
    paths = {k: folder() / f"{k}.geojson" for k in ("lines-10k", "lines-100k", "one-200k")}
    if all(p.exists() for p in paths.values()):
        return paths
    rng = np.random.default_rng(11)
    walks = rng.normal(0, 0.05, (LINES, POINTS, 2)).cumsum(axis=1)
    walks += rng.uniform(0, 100, (LINES, 1, 2))
    walks = np.round(walks, 5)
    features = [
        {"type": "Feature", "properties": {"name": f"r{i}"},
         "geometry": {"type": "LineString", "coordinates": w.tolist()}}
        for i, w in enumerate(walks)
    ]  # fmt: skip
    _write(paths["lines-10k"], features)
    _write(paths["lines-100k"], features * 10)
    one = np.round(rng.normal(0, 0.05, (LINES * POINTS, 2)).cumsum(axis=0), 5)
    line = {"type": "LineString", "coordinates": one.tolist()}
    _write(
        paths["one-200k"], [{"type": "Feature", "properties": {"name": "one"}, "geometry": line}]
    )
    return paths


def _ours(command: str, src: Path, *options: str) -> Callable[[], tuple[float, float]]:
    out = out_folder() / f"{src.stem}.{command}"
    return process(cardinal(command, "-q", *options, src, "-o", out))


def collection_rows(repeats: int, check_repeats: int, scale: bool) -> list[Row]:
    """The rows of the module notes; ``scale`` adds the 100,000-feature run."""
    paths = inputs()
    many, one = paths["lines-10k"], paths["one-200k"]
    d3 = process(["node", BENCH / "d3_geojson.mjs", many, out_folder() / "d3-lines.txt"])
    rows = []
    # the one curve side by side with the collection: the per point rows are ratios of
    # runs made in the same minutes, as the machine's speed drifts
    path, svg, peer, *single = alternate(
        [_ours("path", many), _ours("svg", many), d3, _ours("path", one), _ours("svg", one)],
        repeats,
    )
    n = "1e4 x 20"
    rows.append(_row("collection path vs d3-shape", n, path, "d3-shape", peer, 0.5))
    rows.append(_row("collection svg vs d3-shape", n, svg, "d3-shape", peer, 0.5))
    # this interpreter: bench_setup.ensure_peers installs catsmoothing beside cardinal
    cat = process([sys.executable, BENCH / "catsmoothing_peer.py", many,
                   out_folder() / "cat.geojson", "305"])  # fmt: skip
    sample, sample_one, theirs = alternate(
        [_ours("sample", many, "--format", "geojson"), _ours("sample", one, "--format", "geojson"),
         cat], 1, warm=False,
    )  # fmt: skip
    rows.append(_row("collection sample geojson vs catsmoothing", n, sample, "catsmoothing",
                     theirs, 0.2, "305 points a line, both"))  # fmt: skip
    check, check_one = alternate(
        [_ours("check", many, "--format", "json"), _ours("check", one, "--format", "json")],
        check_repeats, warm=False,
    )  # fmt: skip
    rows.append(_row("collection check vs path", n, check, "cardinal path", path, 3.0))
    pairs = [("path", path, single[0]), ("svg", svg, single[1]), ("sample", sample, sample_one),
             ("check", check, check_one)]  # fmt: skip
    for name, ours, alone in pairs:
        rows.append(_row(f"per point: collection {name} vs one curve", "2e5 points", ours,
                         "one curve", alone, 1.5))  # fmt: skip
    memory = Row("peak memory: collection path vs one curve", "2e5 points", path.peak,
                 "one curve", single[0].peak, 1.5, unit="MB")  # fmt: skip
    rows.append(memory)
    if scale:
        (big,) = alternate([_ours("path", paths["lines-100k"])], 1, warm=False)
        rows.append(_row("collection path, 1e5 vs 1e4 features", "1e5 x 20", big, "1e4 x 20",
                         path, 11.0))  # fmt: skip
    return rows
