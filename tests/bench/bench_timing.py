"""Timing whole processes: wall time and the peak resident memory of that one child.

Each command is started by a tiny launcher (``python -I -S``, about 9 MB) that
spawns it, times it from spawn to exit and reads its ``rusage`` with
``os.wait4``: the ``ru_maxrss`` of that one child, not a running maximum over
all children as ``RUSAGE_CHILDREN`` would be.  The launcher is needed because
Linux carries the spawning process's resident size into the child's
``ru_maxrss`` (the memory it had at ``exec``); spawned from this numpy-sized
process every small command would read about 80 MB.  Runs of ours and the
peer's alternate, so a noisy neighbour on a shared machine slows both alike.
"""

from __future__ import annotations

import os
import statistics
import subprocess
import sys
import tempfile
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

CARDINAL = Path(sys.executable).with_name("cardinal")
# modules `path` should not need (svgwrite and cli.write.svgdoc are for `svg` only)
HEAVY = ("shapely", "svgwrite", "scipy", "cli.write.svgdoc", "spline.analysis.crossings",
         "spline.report")  # fmt: skip


@dataclass
class Runs:
    """Wall times (s) and per-run peak memory (MB) of repeated runs."""

    seconds: list[float] = field(default_factory=list)
    peak_mb: list[float] = field(default_factory=list)

    @property
    def median(self) -> float:
        return statistics.median(self.seconds)

    @property
    def peak(self) -> float:
        return max(self.peak_mb) if self.peak_mb else float("nan")


def cardinal(*args: str | Path) -> list[str]:
    """The installed console script, as people run it."""
    return [str(CARDINAL), *map(str, args)]


LAUNCHER = """
import os, sys, time
start = time.perf_counter()
pid = os.posix_spawnp(sys.argv[2], sys.argv[2:], os.environ)
_, status, usage = os.wait4(pid, 0)
seconds = time.perf_counter() - start
with open(sys.argv[1], "w") as out:
    out.write(f"{seconds!r} {usage.ru_maxrss}")
sys.exit(os.waitstatus_to_exitcode(status))
"""


def run_once(argv: Sequence[str | Path], env: dict[str, str] | None = None) -> tuple[float, float]:
    """Wall seconds and peak MB of one process; raises with its stderr when it fails."""
    with tempfile.TemporaryDirectory() as folder, tempfile.TemporaryFile() as err:
        result = Path(folder) / "rusage"
        launch = [sys.executable, "-I", "-S", "-c", LAUNCHER, result, *argv]
        done = subprocess.run(
            [str(a) for a in launch], stdout=subprocess.DEVNULL, stderr=err, env=env
        )
        if done.returncode != 0:
            err.seek(0)
            text = err.read().decode(errors="replace")[-2000:]
            raise RuntimeError(f"{' '.join(map(str, argv))} exited {done.returncode}: {text}")
        seconds, kib = result.read_text().split()
    return float(seconds), int(kib) / 1024.0


def alternate(
    jobs: Sequence[Callable[[], tuple[float, float]]], repeats: int, warm: bool = True
) -> list[Runs]:
    """Run each job ``repeats`` times, interleaved, after one untimed warm-up round."""
    if warm:
        for job in jobs:
            job()
    runs = [Runs() for _ in jobs]
    for _ in range(repeats):
        for job, into in zip(jobs, runs, strict=True):
            seconds, peak = job()
            into.seconds.append(seconds)
            into.peak_mb.append(peak)
    return runs


def process(
    argv: Sequence[str | Path], env: dict[str, str] | None = None
) -> Callable[[], tuple[float, float]]:
    """A job running ``argv`` as a whole process."""
    return lambda: run_once(argv, env)


def heavy_imports(args: Sequence[str | Path]) -> list[str]:
    """The heavy modules a ``cardinal`` command imports (``python -X importtime``)."""
    argv = [sys.executable, "-X", "importtime", "-m", "cli.main", *map(str, args)]
    done = subprocess.run(argv, capture_output=True, text=True, check=True)
    found = set()
    for line in done.stderr.splitlines():
        if "|" in line:
            name = line.rsplit("|", 1)[1].strip()
            found.update(h for h in HEAVY if name == h or name.startswith(h + "."))
    return sorted(found)


def env_with(**extra: str) -> dict[str, str]:
    """This environment plus ``extra``."""
    env = dict(os.environ)
    env.update(extra)
    return env
