"""Shared helpers of the command-line tests: a CliRunner wrapper, a path-data parser, goldens.

The path-data parser is written from the SVG grammar, not from ``cli/``: it
turns ``M``, ``C``, ``Q`` and ``Z`` commands back into cubic Bezier segments
(a ``Q`` with control point ``q`` is the cubic ``p0 + 2/3 (q - p0)``,
``p1 + 2/3 (q - p1)``).

Goldens live in ``tests/golden/``; numbers in them are compared with a
relative tolerance of 1e-9 (absolute 1e-12 near zero), everything else
exactly.  Regenerate them after an intended change with::

    UPDATE_GOLDEN=1 .venv/bin/python -m pytest tests/cli/test_cli_path.py \
        tests/cli/test_cli_check.py

and review the diff by hand (``git diff tests/golden``) before committing.
"""

from __future__ import annotations

import math
import os
import re
import sys
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner, Result
from hypothesis import settings as hypothesis_settings

from cli.main import cardinal

# CI runs a fixed set of examples (the same every run: a green run stays green);
# local runs keep exploring new ones.  No deadlines: the machines are shared.
hypothesis_settings.register_profile("ci", derandomize=True, deadline=None, database=None)
if os.environ.get("CI"):
    hypothesis_settings.load_profile("ci")

TESTS = Path(__file__).resolve().parent
REPO = TESTS.parent
# the tests mirror the code (tests/cli/..., tests/spline/...); their shared helpers
# (paper_reference, crossings_reference, figures, fuzz_readers) sit here
if str(TESTS) not in sys.path:
    sys.path.insert(0, str(TESTS))
SAMPLES = REPO / "samples"
GOLDEN = TESTS / "golden"
# the inputs `make demo` renders (the data extensions), not the scripts or notes beside them
DATA_SUFFIXES = {".csv", ".tsv", ".txt", ".json", ".geojson"}
SAMPLE_NAMES = sorted(
    p.name for p in SAMPLES.iterdir() if p.is_file() and p.suffix in DATA_SUFFIXES
)

# the formatter's contract: fixed point, no exponent, no trailing zeros
FIXED = re.compile(r"-?(?:0|[1-9][0-9]*)(?:\.[0-9]*[1-9])?")
_TOKEN = re.compile(r"[MCQZ]|[^MCQZ\s,]+")
_ANY_NUMBER = re.compile(r"-?\d+(?:\.\d+)?(?:[eE][-+]?\d+)?")


@dataclass(frozen=True)
class Run:
    """What one command did: exit code, stdout bytes, stderr lines."""

    code: int
    out: bytes
    err: list[str]

    @property
    def text(self) -> str:
        return self.out.decode("utf-8")


def invoke(args: Sequence[str], stdin: bytes | str | None = None) -> Run:
    """Run ``cardinal ARGS`` in-process; fail on any escaped exception or traceback."""
    data = stdin.encode() if isinstance(stdin, str) else stdin
    result: Result = CliRunner().invoke(cardinal, list(args), input=data)
    if result.exception is not None and not isinstance(result.exception, SystemExit):
        raise AssertionError(f"cardinal {' '.join(args)} raised") from result.exception
    assert "Traceback" not in result.stderr
    return Run(result.exit_code, result.stdout_bytes, result.stderr.splitlines())


@pytest.fixture
def cli() -> Callable[..., Run]:
    """``cli("path", "a.csv", stdin=b"...")``: the command, run through CliRunner."""

    def run(*args: str, stdin: bytes | str | None = None) -> Run:
        return invoke(args, stdin)

    return run


@pytest.fixture
def in_repo(monkeypatch: pytest.MonkeyPatch) -> Path:
    """Work from the repository root, so that sources read ``samples/...``."""
    monkeypatch.chdir(REPO)
    return REPO


def subpaths(d: str) -> list[str]:
    """The subpaths of path data, each from its ``M`` (a shape's rings are one path)."""
    return [part for part in re.split(r"(?=M)", d) if part]


def parse_path(d: str) -> tuple[np.ndarray, bool, list[str]]:
    """Path data as cubic segments ``(k, 4, 2)`` (y as written), closed flag, command letters.

    Only one subpath (one ``M``) is accepted: ``path`` never splits.  Every number must be
    fixed point without trailing zeros or ``-0``; a closed path must end at its start.
    """
    tokens = _TOKEN.findall(d)
    assert tokens and tokens[0] == "M", d[:40]
    segments: list[list[tuple[float, float]]] = []
    letters: list[str] = []
    closed = False

    def pair(j: int) -> tuple[float, float]:
        x, y = tokens[j], tokens[j + 1]
        assert FIXED.fullmatch(x) and FIXED.fullmatch(y), (x, y)
        assert "-0" not in (x, y), "negative zero"
        return float(x), float(y)

    here = pair(1)
    i = 3
    while i < len(tokens):
        letter = tokens[i]
        assert not closed, "nothing may follow Z"
        if letter == "C":
            c1, c2, end = pair(i + 1), pair(i + 3), pair(i + 5)
            i += 7
        elif letter == "Q":
            q, end = pair(i + 1), pair(i + 3)
            c1 = tuple(h + 2 / 3 * (a - h) for h, a in zip(here, q, strict=True))
            c2 = tuple(e + 2 / 3 * (a - e) for e, a in zip(end, q, strict=True))
            i += 5
        elif letter == "Z":
            closed, i = True, i + 1
            continue
        else:
            raise AssertionError(f"unexpected command {letter!r} in {d[:60]!r}")
        segments.append([here, c1, c2, end])  # type: ignore[list-item]
        letters.append(letter)
        here = end
    if closed:
        assert segments[-1][3] == segments[0][0], "a closed path ends where it starts"
    return np.array(segments, dtype=np.float64), closed, letters


def numbers_close(a: float, b: float, rel: float = 1e-9, floor: float = 1e-12) -> bool:
    return math.isclose(a, b, rel_tol=rel, abs_tol=floor)


def assert_same_numbers(got: str, want: str, what: str) -> None:
    """Equal text apart from numbers, and numbers within 1e-9 relative."""
    got_skeleton = _ANY_NUMBER.sub("#", got)
    want_skeleton = _ANY_NUMBER.sub("#", want)
    assert got_skeleton == want_skeleton, f"{what}: text differs from the golden"
    got_numbers = [float(v) for v in _ANY_NUMBER.findall(got)]
    want_numbers = [float(v) for v in _ANY_NUMBER.findall(want)]
    for j, (g, w) in enumerate(zip(got_numbers, want_numbers, strict=True)):
        assert numbers_close(g, w), f"{what}: number {j} is {g!r}, golden {w!r}"


@pytest.fixture
def golden() -> Callable[[str, str], None]:
    """``golden(name, text)``: compare with ``tests/golden/name`` (or write it, UPDATE_GOLDEN=1)."""

    def compare(name: str, text: str) -> None:
        path = GOLDEN / name
        if os.environ.get("UPDATE_GOLDEN"):
            GOLDEN.mkdir(exist_ok=True)
            path.write_text(text, encoding="utf-8", newline="\n")
            return
        assert path.exists(), f"missing golden {name}: run with UPDATE_GOLDEN=1 and review it"
        assert_same_numbers(text, path.read_text(encoding="utf-8"), name)

    return compare


def bezier_points(segments: np.ndarray, s: np.ndarray) -> np.ndarray:
    """Points ``(k, m, 2)`` of cubic segments at parameters ``s`` ``(m,)``: Bernstein sums."""
    u = 1.0 - s
    w = np.stack([u**3, 3 * u * u * s, 3 * u * s * s, s**3])  # (4, m)
    return np.einsum("jm,kjd->kmd", w, segments)


def files_in(folder: Path) -> list[str]:
    """Every name in ``folder``, hidden ones (partial files) included."""
    return sorted(p.name for p in folder.iterdir())


def sample_curves(name: str) -> list[tuple[list[tuple[float, float]], bool]]:
    """The curves of ``samples/<name>`` as (points, closed), read independently of ``cli/``.

    Written for the files in ``samples/`` only: the closing duplicate closes a
    curve and is dropped; repeated consecutive points are dropped, as the
    README documents.
    """
    import json

    text = (SAMPLES / name).read_text(encoding="utf-8")
    raw: list[tuple[list[tuple[float, float]], bool | None]] = []
    if name.endswith((".json", ".geojson")):
        doc = json.loads(text)
        if isinstance(doc, dict) and doc.get("type") == "Feature":
            raw = [([tuple(q[:2]) for q in ring], True) for ring in doc["geometry"]["coordinates"]]
        else:
            for item in doc if isinstance(doc, list) else [doc]:
                raw.append(([tuple(q) for q in item["points"]], item.get("closed")))
    else:
        rows = [line.split("#")[0].strip() for line in text.splitlines()]
        table = [re.split(r"[,\t ]+", r) for r in rows if r]
        header = table[0] if not _is_number(table[0][0]) and table[0][0] != "" else None
        body = table[1:] if header else table
        if header and "curve" in header:
            groups: dict[str, list[tuple[float, float]]] = {}
            c, x, y = (header.index(k) for k in ("curve", "x", "y"))
            for row in body:
                groups.setdefault(row[c], []).append((float(row[x]), float(row[y])))
            raw = [(pts, None) for pts in groups.values()]
        else:
            raw = [([(float(r[0]), float(r[1])) for r in body], None)]
    curves = []
    for pts, closed in raw:
        loops = len(pts) > 1 and pts[-1] == pts[0]
        shut = loops if closed is None else closed
        if shut and loops:
            pts = pts[:-1]
        kept = [q for j, q in enumerate(pts) if j == 0 or q != pts[j - 1]]
        curves.append((kept, bool(shut)))
    return curves


def _is_number(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


def run_with_warnings(
    args: Sequence[str], stdin: bytes | None = None
) -> tuple[int, bytes, list[str]]:
    """``cardinal ARGS`` in-process: exit code, stdout, stderr lines (warnings included).

    A warning would be printed to stderr by a real process: it counts as a line.
    """
    import warnings

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        result = CliRunner().invoke(cardinal, list(args), input=stdin)
    if result.exception is not None and not isinstance(result.exception, SystemExit):
        raise AssertionError(f"cardinal {' '.join(args)} raised") from result.exception
    lines = result.stderr.splitlines() + [f"warning: {w.message}" for w in caught]
    return result.exit_code, result.stdout_bytes, lines
