"""The benchmark's one table: rows, the plain-text print, JSON and Markdown.

``ratio`` is always ours / the peer's (times, or MB for the memory row), so a
target is always an upper bound on it: "at least 20x faster" is ``<= 0.05``,
"at least 50% of the rate" is ``<= 2``.  A row without a target is context.
"""

from __future__ import annotations

import json
import math
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

COLUMNS = (
    "workload",
    "n",
    "ours",
    "peer",
    "peer's",
    "ratio",
    "target",
    "result",
    "MB ours",
    "MB peer",
)


@dataclass
class Row:
    """One line: medians in ``unit`` (s, or MB for memory), a target bound on the ratio."""

    workload: str
    n: str
    ours: float
    peer: str
    theirs: float
    target: float | None = None
    ours_mb: float | None = None
    peer_mb: float | None = None
    unit: str = "s"
    note: str = ""
    extra_ok: bool = True  # a second condition of the target (memory: at most 400 MB)
    target_text: str = ""
    ours_runs: list[float] = field(default_factory=list)
    peer_runs: list[float] = field(default_factory=list)

    @property
    def ratio(self) -> float:
        return self.ours / self.theirs if self.theirs > 0 else math.inf

    @property
    def result(self) -> str:
        if self.target is None:
            return ""
        return "pass" if self.ratio <= self.target and self.extra_ok else "MISS"

    def cells(self) -> list[str]:
        target = self.target_text or ("" if self.target is None else f"<= {self.target:g}")
        return [
            self.workload,
            self.n,
            _value(self.ours, self.unit),
            self.peer,
            _value(self.theirs, self.unit),
            f"{self.ratio:.3g}",
            target,
            self.result,
            _mb(self.ours_mb),
            _mb(self.peer_mb),
        ]


def _value(x: float, unit: str) -> str:
    if unit == "MB":
        return f"{x:.0f} MB"
    if unit == "points":
        return f"{x:.0f} points"
    return f"{x:.3g} s" if x >= 1 else f"{x * 1e3:.3g} ms"


def _mb(x: float | None) -> str:
    if x is None or not math.isfinite(x):
        return ""
    return f"{x:.0f}" if x >= 10 else f"{x:.2g}"


def text_table(rows: list[Row]) -> str:
    """Aligned columns for the terminal, then the notes."""
    grid = [list(COLUMNS)] + [row.cells() for row in rows]
    widths = [max(len(line[j]) for line in grid) for j in range(len(COLUMNS))]
    lines = [
        "  ".join(cell.ljust(w) for cell, w in zip(line, widths, strict=True)) for line in grid
    ]
    lines.insert(1, "  ".join("-" * w for w in widths))
    return "\n".join(lines + _notes(rows))


def _notes(rows: list[Row]) -> list[str]:
    return [f"  {row.workload} ({row.n}): {row.note}" for row in rows if row.note]


def markdown_table(rows: list[Row], machine: dict[str, str], mode: str) -> str:
    """The README's table, with the machine it came from."""
    head = "| " + " | ".join(COLUMNS) + " |"
    rule = "| " + " | ".join("---" for _ in COLUMNS) + " |"
    body = ["| " + " | ".join(c.replace("|", "\\|") for c in row.cells()) + " |" for row in rows]
    about = [f"- {key}: {value}" for key, value in machine.items()]
    notes = [f"- {line.strip()}" for line in _notes(rows)]
    intro = (
        f"Benchmark (`tests/bench/run.py`, {mode} run): medians; ratio = ours / the peer's, "
        "so every target is an upper bound on it; MB = peak resident memory (whole processes) or "
        "tracemalloc peak (library calls)."
    )
    return "\n".join([intro, "", head, rule, *body, "", *notes, "", "Machine:", "", *about]) + "\n"


def write_results(rows: list[Row], machine: dict[str, str], mode: str, folder: Path) -> None:
    """``results.json`` (every run's numbers) and ``results.md``."""
    data: dict[str, Any] = {"mode": mode, "machine": machine, "rows": []}
    for row in rows:
        item = asdict(row)
        finite = math.isfinite(row.ratio)
        item.update(ratio=row.ratio if finite else None, result=row.result or None)
        data["rows"].append(item)
    (folder / "results.json").write_text(json.dumps(data, indent=1) + "\n")
    (folder / "results.md").write_text(markdown_table(rows, machine, mode))
