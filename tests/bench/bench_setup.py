"""The benchmark's peers, inputs and machine description.

Notation: ``p`` points ``(n, 2)``, ``n`` points per curve, ``r`` radius,
``theta`` polar angle.  The curves are star-shaped contours ``r(theta)`` with a
``1/f^1.5`` spectrum of random phases (a coastline-like outline whose polygon
never crosses itself), sampled at angles with random steps (chords differ by
a factor of up to 7), the larger side about 24 units so that ``cardinal``'s
default precision is 3 decimals, the same as d3-shape's default ``digits``.
"""

from __future__ import annotations

import importlib.util
import json
import os
import platform
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np

BENCH = Path(__file__).resolve().parent
ROOT = BENCH.parents[1]
DEFAULT_FOLDER = ROOT / "build" / "bench"
_FOLDER = [DEFAULT_FOLDER]  # where inputs, outputs and results go (run.py --folder)
SEED = 6
INPUTS_VERSION = 1  # bump when the generator changes, so stale inputs are rebuilt
SMALL_POINTS = 50


def ensure_peers() -> None:
    """Install d3-shape (npm, from the lockfile) and scipy/splines/catsmoothing (pip) when
    missing."""
    for tool in ("node", "npm"):
        if shutil.which(tool) is None:
            sys.exit(f"bench: `{tool}` is not on PATH; install Node.js for the d3-shape peer")
    if not (BENCH / "node_modules" / "d3-shape" / "package.json").exists():
        print("bench: npm ci (d3-shape) in tests/bench", file=sys.stderr)
        subprocess.run(["npm", "ci", "--no-audit", "--no-fund"], cwd=BENCH, check=True)
    missing = [m for m in ("scipy", "splines") if importlib.util.find_spec(m) is None]
    if importlib.util.find_spec("catsmoothing") is None:  # the collection rows' peer
        missing.append("catsmoothing==0.4.1")
    if missing:
        print(f"bench: pip install {' '.join(missing)}", file=sys.stderr)
        subprocess.run([sys.executable, "-m", "pip", "install", "-q", *missing], check=True)


def contour(n: int, seed: int, closed: bool) -> np.ndarray:
    """``n`` points ``(n, 2)`` on a random star-shaped contour (open: 0.9 of a turn)."""
    rng = np.random.default_rng(seed)
    grid = 1 << max(int(np.ceil(np.log2(8 * n))), 10)
    f = np.arange(grid // 2 + 1)
    top = max(n // 20, 8)  # the shortest wave still spans about 20 points
    amp = np.where((f >= 1) & (f <= top), np.maximum(f, 1) ** -1.5, 0.0)
    spectrum = amp * np.exp(2j * np.pi * rng.random(len(f)))
    wave = np.fft.irfft(spectrum, grid)
    wave *= 0.15 / wave.std()
    step = rng.uniform(0.25, 1.75, n)
    turn = 2 * np.pi if closed else 1.8 * np.pi
    theta = turn * (np.cumsum(step) - step[0]) / step.sum()
    at = np.linspace(0.0, 2 * np.pi, grid + 1)
    r = 10.0 * np.exp(np.interp(theta, at, np.append(wave, wave[0])))
    return np.column_stack([r * np.cos(theta), r * np.sin(theta)])


def write_csv(path: Path, p: np.ndarray) -> None:
    """An ``x,y`` CSV with 9 decimals (distinct points at every size)."""
    with open(path, "w", encoding="ascii") as out:
        out.write("x,y\n")
        np.savetxt(out, p, fmt="%.9f", delimiter=",")


def folder() -> Path:
    """The benchmark's folder: ``build/bench`` unless ``use_folder`` chose another."""
    return _FOLDER[0]


def use_folder(path: Path) -> None:
    _FOLDER[0] = path.resolve()


def out_folder() -> Path:
    """Where the commands write (made again when missing: the checkout is shared)."""
    path = folder() / "out"
    path.mkdir(parents=True, exist_ok=True)
    return path


def curve_file(n: int, closed: bool) -> Path:
    return folder() / f"{'closed' if closed else 'open'}-{n}.csv"


def small_files(count: int) -> list[Path]:
    return [folder() / "small" / f"small-{i:04d}.csv" for i in range(count)]


def ensure_inputs(sizes: list[int], small: int) -> None:
    """Write the inputs once per generator version (fixed seeds, so always the same)."""
    stamp = folder() / "inputs.json"
    want = {"version": INPUTS_VERSION, "seed": SEED, "numpy": np.__version__}
    if stamp.exists() and json.loads(stamp.read_text()) != want:
        shutil.rmtree(folder() / "small", ignore_errors=True)
        for old in folder().glob("*.csv"):
            old.unlink()
    (folder() / "small").mkdir(parents=True, exist_ok=True)
    for n in sizes:
        for closed in (True, False):
            if not curve_file(n, closed).exists():
                write_csv(curve_file(n, closed), contour(n, SEED + n + closed, closed))
    for i, path in enumerate(small_files(small)):
        if not path.exists():
            write_csv(path, contour(SMALL_POINTS, 10_000 + i, True))
    stamp.write_text(json.dumps(want))


def _first(path: str, key: str) -> str:
    try:
        for line in Path(path).read_text().splitlines():
            if line.startswith(key):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return "unknown"


def _version(argv: list[str]) -> str:
    try:
        return subprocess.run(argv, capture_output=True, text=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def machine() -> dict[str, str]:
    """What the numbers were measured on."""
    import scipy
    import splines

    d3 = json.loads((BENCH / "node_modules" / "d3-shape" / "package.json").read_text())
    return {
        "cpu": _first("/proc/cpuinfo", "model name"),
        "cores": f"{os.cpu_count()} logical, {len(os.sched_getaffinity(0))} usable",
        "memory": _first("/proc/meminfo", "MemTotal"),
        "os": f"{platform.system()} {platform.release()}",
        "python": platform.python_version(),
        "numpy": np.__version__,
        "scipy": scipy.__version__,
        "splines": getattr(splines, "__version__", "unknown"),
        "node": _version(["node", "--version"]),
        "d3-shape": d3["version"],
        "load average": " ".join(f"{x:.2f}" for x in os.getloadavg()),
        "OPENBLAS_NUM_THREADS": os.environ.get("OPENBLAS_NUM_THREADS", "(unset)"),
        "OPENBLAS_CORETYPE": os.environ.get("OPENBLAS_CORETYPE", "(unset)"),
    }
