"""Fuzzing the command line: generated and mutated CSV, JSON and GeoJSON (issue 5).

The only outcomes allowed for ``cardinal path`` and ``cardinal check`` (no
``--require``) are exit 0 with output, or exit 2 with exactly one stderr line
starting ``cardinal: <stdin>`` (or the file's name); never another exit code,
a traceback, an ``internal error`` or a numpy warning.  The inputs that once
broke a reader or a command live in ``tests/regressions/`` and are replayed
here through the readers (every ``--input-format``) and the four commands.
"""

from __future__ import annotations

import json
import re
from collections.abc import Sequence
from pathlib import Path

import pytest
from conftest import run_with_warnings
from fuzz_readers import read_every_way
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

TESTS = Path(__file__).resolve().parent
SAMPLES = TESTS.parent / "samples"
REGRESSIONS = TESTS / "regressions"
outcome = run_with_warnings
SEEDS = sorted(p.read_bytes() for p in SAMPLES.iterdir() if p.is_file())
FAST = settings(deadline=None, suppress_health_check=[HealthCheck.too_slow], max_examples=75)


def assert_clean(args: Sequence[str], stdin: bytes | None, source: str = "<stdin>") -> int:
    code, out, err = outcome(args, stdin)
    assert not any("Traceback" in e or "internal error" in e for e in err), err
    if code == 0:
        assert out, "success writes something"
        # the source first, then its place as errors give it (a line: ``file:3:``) or none
        named = re.compile(rf"cardinal: warning: {re.escape(source)}(:\d+(:\d+)?)?: ")
        assert all(named.match(e) for e in err), err
    else:
        assert code == 2, (code, err)
        assert len(err) == 1, err
        assert err[0].startswith(f"cardinal: {source}"), err
    return code


# ------------------------------------------------------------------- mutations

INSERTS = [
    *(bytes([c]) for c in b"\x00\"'[]{},;\t\n\r#-e"),
    b"9" * 30,
    b"nan",
    b"1e999",
    b"1e300",
    b'\r"',
    b"\xff",
    b"\xc3",
    "\ufeff".encode(),
    b'"type": "Polygon"',
    b"null",
    b"true",
]
ODD_NUMBERS = [
    *(b"1e300", b"-1.7e308", b"1e-320", b"5e-324", b"-0", b"0", b"1e400", b"NaN", b"1e+99"),
    b"1" + b"0" * 400,
    b"0." + b"0" * 400 + b"1",
    b"123456789012345678901",
]


@st.composite
def mutated(draw: st.DrawFn) -> bytes:
    """A sample file with one to five byte-level mutations."""
    data = bytearray(draw(st.sampled_from(SEEDS)))
    for _ in range(draw(st.integers(1, 5))):
        kinds = ["flip", "delete", "insert", "random", "dup-line", "cut", "number"]
        kind = draw(st.sampled_from(kinds))
        at = draw(st.integers(0, len(data)))
        numbers = list(re.finditer(rb"-?[0-9]+(?:\.[0-9]+)?", data))
        if kind == "number" and numbers:
            m = numbers[draw(st.integers(0, len(numbers) - 1))]
            data[m.start() : m.end()] = draw(st.sampled_from(ODD_NUMBERS))
        elif kind == "flip" and at < len(data):
            data[at] ^= 1 << draw(st.integers(0, 7))
        elif kind == "delete":
            del data[at : at + draw(st.integers(1, 8))]
        elif kind == "insert":
            data[at:at] = draw(st.sampled_from(INSERTS))
        elif kind == "random":
            data[at:at] = draw(st.binary(min_size=1, max_size=6))
        elif kind == "dup-line":
            lines = bytes(data).split(b"\n")
            k = draw(st.integers(0, len(lines) - 1))
            lines[k:k] = [lines[k]] * draw(st.integers(1, 3))
            data = bytearray(b"\n".join(lines))
        elif kind == "cut":
            del data[at:]
    return bytes(data)


@FAST
@given(mutated(), st.sampled_from(["path", "check"]))
def test_mutated_samples_succeed_or_fail_cleanly(data: bytes, command: str) -> None:
    assert_clean([command, "-"], data)


# ------------------------------------------------------------------ generation

CELLS = st.one_of(
    st.integers(-(10**6), 10**6).map(str),
    st.floats(allow_nan=False, allow_infinity=False, min_value=-1e6, max_value=1e6).map(repr),
    st.sampled_from(["", "nan", "inf", "-Infinity", "1e400", "1e-400", "0x10", "1,5", "--1",
                     "1e", ".", "+.5", "5.", "١", "abc", '"3"', '"a,b"', "#", " 7 "]),
)  # fmt: skip


@st.composite
def csv_text(draw: st.DrawFn) -> bytes:
    """Tables: optional header and comment lines, a delimiter, sometimes ragged rows."""
    sep = draw(st.sampled_from([",", "\t", ";", " ", ", "]))
    ncols = draw(st.integers(1, 5))
    header = draw(
        st.one_of(
            st.none(),
            st.lists(
                st.sampled_from(["x", "y", "tx", "ty", "tension", "bias", "curve", "z", "X"]),
                min_size=ncols,
                max_size=ncols,
            ),
        )
    )
    rows = []
    if header:
        rows.append(sep.join(header))
    for _ in range(draw(st.integers(0, 12))):
        width = ncols if draw(st.integers(0, 9)) else draw(st.integers(1, 6))
        rows.append(sep.join(draw(st.lists(CELLS, min_size=width, max_size=width))))
        if not draw(st.integers(0, 7)):
            rows.append(draw(st.sampled_from(["", "# comment", "  ", "x,y"])))
    end = draw(st.sampled_from(["\n", "\r\n", ""]))
    bom = draw(st.sampled_from(["", "\ufeff"]))
    return (bom + end.join(rows) + end).encode("utf-8")


NUMBER = st.one_of(
    st.integers(-1000, 1000),
    st.floats(allow_nan=False, allow_infinity=False, min_value=-1e6, max_value=1e6),
)
JSON_LEAF = st.one_of(NUMBER, st.booleans(), st.none(), st.text(max_size=5))
POINT = st.one_of(
    st.lists(NUMBER, min_size=2, max_size=3), st.lists(JSON_LEAF, max_size=4), JSON_LEAF
)
POINTS = st.one_of(st.lists(POINT, max_size=8), JSON_LEAF)
CURVE = st.fixed_dictionaries(
    {"points": POINTS},
    optional={
        "closed": st.one_of(st.booleans(), JSON_LEAF),
        "name": st.one_of(st.text(max_size=12), JSON_LEAF),
        "tension": st.one_of(st.lists(NUMBER, max_size=8), JSON_LEAF),
        "bias": st.lists(st.floats(-1.5, 1.5), max_size=8),
    },
)
GEOMETRY_TYPES = ["LineString", "MultiLineString", "Polygon", "MultiPolygon", "Point",
                  "MultiPoint", "GeometryCollection", "Circle", 7]  # fmt: skip
GEOMETRY = st.fixed_dictionaries(
    {"type": st.sampled_from(GEOMETRY_TYPES)},
    optional={
        "coordinates": st.one_of(POINTS, st.lists(POINTS, max_size=3), st.lists(
            st.lists(POINTS, max_size=2), max_size=2)),
        "geometries": st.lists(st.fixed_dictionaries({"type": st.just("LineString"),
                                                      "coordinates": POINTS}), max_size=2),
    },
)  # fmt: skip
FEATURE = st.fixed_dictionaries(
    {"type": st.just("Feature"), "geometry": st.one_of(GEOMETRY, st.none())},
    optional={"properties": st.one_of(st.none(), st.fixed_dictionaries(
        {}, optional={"name": st.one_of(st.text(max_size=8), NUMBER, st.booleans())}))},
)  # fmt: skip
DOCUMENT = st.one_of(
    POINTS,
    CURVE,
    st.lists(CURVE, max_size=3),
    GEOMETRY,
    FEATURE,
    st.fixed_dictionaries({"type": st.just("FeatureCollection"),
                           "features": st.lists(st.one_of(FEATURE, JSON_LEAF), max_size=3)}),
)  # fmt: skip


@FAST
@given(csv_text(), st.sampled_from(["path", "check"]), st.sampled_from([[], ["--closed"]]))
def test_generated_tables_succeed_or_fail_cleanly(
    data: bytes, command: str, extra: list[str]
) -> None:
    assert_clean([command, *extra, "-"], data)


@FAST
@given(
    DOCUMENT,
    st.sampled_from(["path", "check"]),
    st.sampled_from(["auto", "json", "geojson"]),
    st.booleans(),
)
def test_generated_json_and_geojson_succeed_or_fail_cleanly(
    doc: object, command: str, fmt: str, ascii_only: bool
) -> None:
    data = json.dumps(doc, ensure_ascii=ascii_only).encode("utf-8", "surrogatepass")
    assert_clean([command, "--input-format", fmt, "-"], data)


@settings(deadline=None, max_examples=40)
@given(st.sampled_from(SEEDS), st.integers(0, 3), st.data())
def test_truncated_files_fail_cleanly_from_a_file_too(
    tmp_path_factory: pytest.TempPathFactory, seed: bytes, cut: int, data: st.DataObject
) -> None:
    """Any prefix of a sample, read from a file: the message names the file."""
    at = data.draw(st.integers(0, len(seed)))
    folder = tmp_path_factory.mktemp("cut")
    (folder / "cut.in").write_bytes(seed[:at])
    assert_clean(["check", str(folder / "cut.in")], None, source=str(folder / "cut.in"))


# ----------------------------------------------------------------- file systems

# where the input comes from, and what stands where the output goes
INPUT_KINDS = ["file", "symlink", "fifo", "folder", "missing", "not-utf8-name", "long-name"]
OUTPUT_KINDS = ["none", "file", "read-only", "symlink", "dangling", "folder", "fifo"]


def place_input(folder: Path, kind: str, data: bytes) -> str:
    """The input ``data`` as ``kind``; a FIFO gets its writer thread."""
    import os
    import threading

    name = {"not-utf8-name": os.fsdecode(b"in\xff.csv"), "long-name": "i" * 250}.get(kind, "in.csv")
    path = folder / name
    if kind == "symlink":
        (folder / "real.csv").write_bytes(data)
        path.symlink_to("real.csv")
    elif kind == "fifo":
        os.mkfifo(path)

        def feed() -> None:
            with open(path, "wb") as pipe:
                pipe.write(data)

        threading.Thread(target=feed, daemon=True).start()
    elif kind == "folder":
        path.mkdir()
    elif kind != "missing":
        path.write_bytes(data)
    return name


def place_output(folder: Path, kind: str) -> None:
    """What stands at ``out.txt`` before the run."""
    import os

    target = folder / "out.txt"
    if kind in ("file", "read-only"):
        target.write_bytes(b"old")
        if kind == "read-only":
            target.chmod(0o444)
    elif kind == "symlink":
        (folder / "elsewhere.txt").write_bytes(b"old")
        target.symlink_to("elsewhere.txt")
    elif kind == "dangling":
        target.symlink_to("nowhere/x.txt")
    elif kind == "folder":
        target.mkdir()
    elif kind == "fifo":
        os.mkfifo(target)


def partials(folder: Path) -> list[str]:
    return [p.name for p in folder.rglob("*") if p.name.endswith(".cardinal-partial")]


@settings(deadline=None, max_examples=60, suppress_health_check=[HealthCheck.too_slow])
@given(
    st.sampled_from(INPUT_KINDS),
    st.sampled_from(OUTPUT_KINDS),
    st.sampled_from(["path", "check", "sample", "svg"]),
    st.sampled_from([b"x,y\n0,0\n4,0\n1,3\n", b"x,y\n0,0\n1,oops\n"]),
)
def test_any_file_system_arrangement_succeeds_or_fails_cleanly(
    tmp_path_factory: pytest.TempPathFactory, source: str, target: str, command: str, data: bytes
) -> None:
    """Inputs and outputs of every kind: exit 0 or one line, never a partial file left.

    A FIFO at the output is read by a thread, as a shell's reader would.
    """
    import os
    import threading

    folder = tmp_path_factory.mktemp("fs")
    name = place_input(folder, source, data)
    place_output(folder, target)
    if target == "fifo":
        threading.Thread(target=lambda: (folder / "out.txt").read_bytes(), daemon=True).start()
    args = [command, str(folder / name), "-o", str(folder / "out.txt")]
    code, out, err = outcome(args, None)
    assert code in (0, 2), (code, err)
    assert not any("Traceback" in e or "internal error" in e for e in err), err
    if code == 2:
        assert len(err) == 1 and err[0].startswith("cardinal: "), err
    assert partials(folder) == []
    if target == "symlink" and code == 0:  # followed once, at the start: its target replaced
        assert (folder / "out.txt").is_symlink() and (
            folder / "elsewhere.txt"
        ).read_bytes() != b"old"
    if target == "read-only" and os.geteuid() != 0:
        assert (folder / "out.txt").read_bytes() == b"old"


# ----------------------------------------------------------------- signals

_WHOLE: dict[tuple[str, ...], bytes] = {}


@settings(deadline=None, max_examples=8, suppress_health_check=[HealthCheck.too_slow])
@given(
    st.sampled_from(["SIGTERM", "SIGHUP", "SIGINT"]),
    st.floats(0.0, 1.5),
    st.sampled_from([["svg", "--closed"], ["sample", "--closed"], ["check", "--format", "json"]]),
)
def test_a_signal_at_any_moment_leaves_the_old_file_or_the_whole_new_one(
    tmp_path_factory: pytest.TempPathFactory, name: str, delay: float, args: list[str]
) -> None:
    import signal
    import subprocess
    import sys
    import time

    import numpy as np

    cardinal = Path(sys.executable).parent / "cardinal"
    folder = tmp_path_factory.mktemp("signal")
    a = np.arange(60_000) * (2 * np.pi / 60_000)
    xy = np.column_stack([np.rint(1e6 * np.cos(a)), np.rint(8e5 * np.sin(a))]).astype(int)
    (folder / "in.csv").write_text("".join(f"{x},{y}\n" for x, y in xy.tolist()))
    (folder / "out.txt").write_bytes(b"old")
    proc = subprocess.Popen([str(cardinal), *args, "in.csv", "-o", "out.txt"], cwd=folder,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE)  # fmt: skip
    time.sleep(delay)
    signum = getattr(signal, name)
    if proc.poll() is None:
        proc.send_signal(signum)
    _, err = proc.communicate(timeout=120)
    assert partials(folder) == []
    written = (folder / "out.txt").read_bytes()
    key = tuple(args)
    if key not in _WHOLE:  # the whole new file, from a run nobody interrupts
        (folder / "whole.txt").unlink(missing_ok=True)
        subprocess.run([str(cardinal), *args, "in.csv", "-o", "whole.txt"], cwd=folder, check=True)
        _WHOLE[key] = (folder / "whole.txt").read_bytes()
        (folder / "whole.txt").unlink()
    if proc.returncode == 0:
        assert written == _WHOLE[key] and err == b""
    elif proc.returncode == 128 + signum:
        assert err == b""
    else:
        # the signal came while Python was starting, before the handlers exist, or
        # after they are gone, once the output is in place: killed by the signal, or
        # a KeyboardInterrupt in Python's own start-up
        assert proc.returncode in (-signum, 1), (proc.returncode, err)
    assert written in (b"old", _WHOLE[key]), written[-40:]


# ----------------------------------------------------------------- regressions

FILES = sorted(p.name for p in REGRESSIONS.iterdir() if p.is_file())
# every input that once broke a reader: the folder may grow, never lose one
KNOWN = {
    "csv-bare-cr-in-quoted-line.csv",
    "fuzz-a3bd5955-bare-cr.txt",
    "huge-coordinates.csv",
    "name-lone-surrogate.json",
    "name-nul.json",
    "subnormal-coordinates.csv",
}


def test_the_regression_folder_keeps_every_known_input() -> None:
    assert KNOWN <= set(FILES), sorted(KNOWN - set(FILES))


@pytest.mark.parametrize("name", FILES)
def test_regressions_replay_cleanly(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, name: str
) -> None:
    data = (REGRESSIONS / name).read_bytes()
    read_every_way(data)  # the readers: InputError or curves, nothing else
    monkeypatch.chdir(tmp_path)
    Path(name).write_bytes(data)
    for args in (["path"], ["check"], ["sample"], ["svg"], ["check", "--format", "json"]):
        assert_clean([*args, name], None, source=name)
        assert_clean([*args, "-"], data)


@pytest.mark.parametrize("kind", ["file", "symlink", "fifo", "pipe"])
def test_the_fuzz_target_reads_back_through_every_kind_of_file(kind: str) -> None:
    from fuzz_readers import read_through

    for data in (b"", b"x,y\n0,0\n1,1\n", bytes(range(256)) * 2000):
        assert read_through(data, kind) == data
