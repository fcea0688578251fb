"""Reliability and security of the command line (issue 5).

Bad input gives exit 2, one stderr line naming the file and the place, and
writes nothing; a ``kill -9`` never leaves a partial output; ``-o`` never
overwrites an input; ``--out-dir`` never writes outside its folder; no name
from the input reaches an SVG unescaped; the same input gives the same bytes.

Expected places come from the inputs themselves (the line and column of the
bad cell, counted by hand; the JSON path of the bad value); expected titles
from the XML 1.0 ``Char`` production and its end-of-line normalisation.
"""

from __future__ import annotations

import json
import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path
from xml.etree import ElementTree

import pytest
from conftest import run_with_warnings
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import cli.read.model

SAMPLES = Path(__file__).resolve().parent.parent / "samples"
COMMANDS = ("svg", "path", "sample", "check")
PARTIAL = re.compile(r"\.(?P<target>.+)\.[^.]+\.cardinal-partial")
HEXAGON = (SAMPLES / "hexagon.csv").read_bytes()
SVG = "{http://www.w3.org/2000/svg}"


run = run_with_warnings


def cardinal_command() -> list[str]:
    """The installed console script next to this interpreter, else ``python -m cli.main``."""
    script = Path(sys.executable).with_name("cardinal")
    return [str(script)] if script.exists() else [sys.executable, "-m", "cli.main"]


def tree(folder: Path) -> dict[str, bytes]:
    """Every file under ``folder`` (hidden ones too) and its bytes."""
    return {
        str(p.relative_to(folder)): p.read_bytes()
        for p in sorted(folder.rglob("*"))
        if p.is_file() and not p.is_symlink()
    }


# ----------------------------------------------------------------------- bad input

NESTED = b"[" * 100_000 + b"]" * 100_000
# fixed bytes with NULs among them and no newline: the error is on line 1
GARBAGE = bytes(b for b in ((i * 7919 + 13) % 256 for i in range(300)) if b != 10)

# (id, input, extra options, place): place is what follows the file name in
# the message, ":line", ":line:column" or ": $json.path", or "" for none.
BAD: list[tuple[str, bytes, tuple[str, ...], str]] = [
    ("empty", b"", (), ""),
    ("blank", b" \n\n\t\n", (), ""),
    ("header-only", b"x,y\n", (), ":1"),
    ("comments-only", b"# nothing\n\n# here\n", (), ""),
    ("one-point-open", b"1,2\n", (), ":1"),
    ("two-points-closed", b"0,0\n1,1\n0,0\n", (), ":1"),
    ("json-two-points-closed", b'{"closed": true, "points": [[0, 0], [1, 1]]}', (), ": $"),
    ("non-numeric", b"x,y\n0,0\n1,abc\n", (), ":3:2"),
    ("nan", b"0,0\nnan,1\n", (), ":2:1"),
    ("inf", b"0,0\n1,inf\n", (), ":2:2"),
    ("minus-infinity", b"0,0\n1,-Infinity\n", (), ":2:2"),
    ("overflow", b"0,0\n1,1e400\n", (), ":2:2"),
    ("json-nan", b"[[0, 0], [1, NaN]]", (), ": $[1][1]"),
    ("json-infinity", b"[[0, 0], [Infinity, 1]]", (), ": $[1][0]"),
    ("json-overflow", b"[[0, 0], [1, 1e400]]", (), ": $[1][1]"),
    ("ragged", b"0,0\n1,1,1\n2,0\n", (), ":2"),
    ("mixed-delimiters", b"0,0\n1;1\n2,0\n", (), ":2"),
    ("not-utf8", b"x,y\n0,0\n\xff,1\n", (), ":3"),
    ("utf16", "x,y\n0,0\n1,1\n".encode("utf-16"), (), ":1"),
    ("garbage", GARBAGE, (), ":1"),
    ("json-syntax", b"[[0, 0], [1, 1]", (), ":1:16"),
    ("json-deep", NESTED, (), ":1:65"),
    ("json-string-points", b'{"points": "abc"}', (), ": $.points"),
    ("json-bool-number", b"[[0, 0], [1, true]]", (), ": $[1][1]"),
    ("json-closed-type", b'{"points": [[0, 0], [1, 1]], "closed": "yes"}', (), ": $.closed"),
    ("json-name-type", b'{"points": [[0, 0], [1, 1]], "name": 5}', (), ": $.name"),
    ("json-object-no-points", b"{}", (), ": $"),
    ("json-empty-list", b"[]", (), ": $"),
    ("geojson-point", b'{"type": "Point", "coordinates": [0, 0]}', (), ": $"),
    ("geojson-multipoint", b'{"type": "MultiPoint", "coordinates": [[0, 0]]}', (), ": $"),
    ("geojson-no-coords", b'{"type": "LineString", "coordinates": []}', (), ": $.coordinates"),
    ("geojson-null-geometry", b'{"type": "Feature", "geometry": null}', (), ": $.geometry"),
    ("missing-tx", b"x,y,tx,ty\n0,0,1,0\n1,1,,1\n", ("--tangents", "given"), ":3:3"),
    ("no-tangent-columns", b"x,y\n0,0\n1,1\n", ("--tangents", "given"), ":1"),
    ("negative-tension", b"x,y,tension\n0,0,-1\n1,1,1\n", (), ":2:3"),
    ("bias-out-of-range", b"x,y,bias\n0,0,1\n1,1,0\n", ("--bias", "manual"), ":2:3"),
    (
        "json-negative-tension",
        b'{"points": [[0, 0], [1, 1]], "tension": [1, -1]}',
        (),
        ": $.tension[1]",
    ),
    # beyond the library's range (+-1e75): the place is the number's
    ("huge-coordinate", b"0,0\n1e300,0\n1e300,1e300\n", (), ":2:1"),
    ("json-huge-coordinate", b"[[0, 0], [1e300, 0]]", (), ": $[1][0]"),
    # issue 5's additions
    ("one-point-curve-in-column", b"curve,x,y\na,0,0\nb,1,1\na,2,2\n", ("--strict",), ":3"),
    ("nul-in-number", b"0,0\n1,2\x003\n2,0\n", (), ":2"),
    ("million-columns", b",".join([b"1"] * 1_000_000) + b"\n", (), ":1"),
    ("million-columns-late", b"0,0\n1,1\n" + b",".join([b"1"] * 1_000_000) + b"\n", (), ":3"),
]


def message_pattern(source: str, place: str) -> re.Pattern[str]:
    return re.compile(re.escape(f"cardinal: {source}{place}: ") + r"\S")


@pytest.mark.parametrize("command", COMMANDS)
@pytest.mark.parametrize(("data", "extra", "place"), [c[1:] for c in BAD], ids=[c[0] for c in BAD])
def test_bad_input_exits_2_with_one_line_and_writes_nothing(
    tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
    command: str,
    data: bytes,
    extra: tuple[str, ...],
    place: str,
) -> None:
    monkeypatch.chdir(tmp_path)
    Path("bad.in").write_bytes(data)
    Path("old.out").write_bytes(b"the old output\n")
    before = tree(tmp_path)
    for source, stdin in (("bad.in", None), ("<stdin>", data)):
        for target in ("new.out", "old.out"):
            argv = [command, "-o", target, *extra, "bad.in" if stdin is None else "-"]
            code, out, err = run(argv, stdin)
            assert code == 2, (argv, err)
            assert len(err) == 1, err
            assert message_pattern(source, place).match(err[0]), err[0]
            assert out == b""
            assert tree(tmp_path) == before  # no new file, no partial, old.out untouched


def test_bad_input_in_a_batch_is_reported_and_the_good_ones_are_written(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(tmp_path)
    Path("out").mkdir()
    Path("good.csv").write_bytes(HEXAGON)
    Path("bad.csv").write_bytes(b"0,0\n1,nan\n")
    Path("out/bad.svg").write_bytes(b"old")
    code, _, err = run(["svg", "--out-dir", "out", "bad.csv", "good.csv"])
    assert code == 2
    assert err == ["cardinal: bad.csv:2:2: not a finite number in column 2: 'nan'"]
    assert sorted(os.listdir("out")) == ["bad.svg", "good.svg"]
    assert Path("out/bad.svg").read_bytes() == b"old"
    # path, sample and check write one output: nothing at all when one input is bad
    for command in ("path", "sample", "check"):
        code, _, err = run([command, "good.csv", "bad.csv", "-o", "all.out"])
        assert (code, len(err)) == (2, 1)
        assert not Path("all.out").exists()


def test_ten_million_identical_lines(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)
    data = b"1,2\n" * 10_000_000
    Path("big.csv").write_bytes(data)
    Path("old.txt").write_bytes(b"old")
    code, out, err = run(["check", "big.csv", "-o", "old.txt"])
    # every line is the first point: one distinct point, and the last equals the first
    assert (code, out, len(err)) == (2, b"", 1)
    assert message_pattern("big.csv", ":1").match(err[0]), err
    code, out, err = run(["path", "-o", "new.txt"], data)
    assert (code, out, len(err)) == (2, b"", 1)
    assert message_pattern("<stdin>", ":1").match(err[0]), err
    assert sorted(os.listdir()) == ["big.csv", "old.txt"]
    assert Path("old.txt").read_bytes() == b"old"


@pytest.mark.parametrize(
    "options",
    [
        ["--tension", "-1"],
        ["--bias-value", "1"],
        ["--precision", "18"],
        ["--tangents", "magic"],
        ["--input-format", "xml"],
        ["--no-such-option"],
    ],
)
def test_bad_option_values_are_usage_errors(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, options: list[str]
) -> None:
    monkeypatch.chdir(tmp_path)
    Path("h.csv").write_bytes(HEXAGON)
    code, out, err = run(["path", "h.csv", "-o", "out.txt", *options])
    assert (code, out) == (2, b"")
    assert not any("Traceback" in line for line in err)
    assert sorted(os.listdir()) == ["h.csv"]


def test_input_size_limit_is_a_clean_error(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)
    monkeypatch.setattr(cli.read.model, "MAX_INPUT_BYTES", 100)
    Path("ok.csv").write_bytes(b"0,0\n1,1\n")
    Path("big.csv").write_bytes(b"0,0\n" * 25 + b"1,1\n")  # 104 bytes
    for source, args, stdin in (
        ("big.csv", ["check", "big.csv"], None),
        ("<stdin>", ["check", "-"], Path("big.csv").read_bytes()),
    ):
        code, out, err = run([*args, "-o", "report.txt"], stdin)
        assert (code, out, len(err)) == (2, b"", 1), err
        assert err[0].startswith(f"cardinal: {source}: 104 bytes, more than the limit of 100")
    assert not Path("report.txt").exists()
    assert run(["check", "ok.csv"])[0] == 0


# ------------------------------------------------------------------ atomic writes

_SELF_KILL = r"""
import os, signal, sys
moment = sys.argv[1]
real_fdopen = os.fdopen

class HalfThenDie:
    def __init__(self, f): self.f = f
    def __enter__(self): return self
    def __exit__(self, *exc): return False
    def write(self, data):
        self.f.write(data[: len(data) // 2]); self.f.flush()
        os.kill(os.getpid(), signal.SIGKILL)

def fdopen(fd, *args, **kwargs):
    return HalfThenDie(real_fdopen(fd, *args, **kwargs))

def replace(src, dst, **kwargs):
    os.kill(os.getpid(), signal.SIGKILL)

if moment == "mid-write":
    os.fdopen = fdopen
else:
    os.replace = replace
sys.argv = ["cardinal", *sys.argv[2:]]
from cli.main import main
main()
"""


@pytest.mark.parametrize("moment", ["mid-write", "before-replace"])
@pytest.mark.parametrize(
    ("args", "target"),
    [
        (["svg", "in.csv", "-o", "out.svg"], "out.svg"),
        (["svg", "in.csv", "--out-dir", "dir"], "dir/in.svg"),
        (["check", "in.csv", "--format", "json", "-o", "out.json"], "out.json"),
    ],
)
def test_a_killed_write_leaves_the_old_file_and_a_recognisable_partial(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, args: list[str], target: str, moment: str
) -> None:
    (tmp_path / "in.csv").write_bytes(HEXAGON)
    (tmp_path / "dir").mkdir()
    monkeypatch.chdir(tmp_path)
    assert run(args) == (0, b"", [])
    full = (tmp_path / target).read_bytes()
    (tmp_path / target).write_bytes(b"old bytes\n")
    killed = subprocess.run(
        [sys.executable, "-c", _SELF_KILL, moment, *args], cwd=tmp_path, capture_output=True
    )
    # the hooks are os.fdopen and os.replace, which cli/files.py's replace_in uses
    assert killed.returncode == -signal.SIGKILL, "the kill hook did not fire"
    folder = (tmp_path / target).parent
    assert (tmp_path / target).read_bytes() == b"old bytes\n"
    partials = [n for n in os.listdir(folder) if n.endswith(".cardinal-partial")]
    assert len(partials) == 1, os.listdir(folder)
    match = PARTIAL.fullmatch(partials[0])
    assert match and match["target"] == Path(target).name  # it says what it is, and for what
    stale = (folder / partials[0]).read_bytes()
    if moment == "mid-write":
        assert 0 < len(stale) < len(full) and full.startswith(stale)
    else:
        assert stale == full
    # the next run is not confused by the stale file: it writes anew and leaves it alone
    assert run(args) == (0, b"", [])
    assert (tmp_path / target).read_bytes() == full
    assert (folder / partials[0]).read_bytes() == stale
    assert sorted(n for n in os.listdir(folder) if n.endswith(".cardinal-partial")) == partials


def big_curve(n: int = 1_000_000) -> bytes:
    """``n`` distinct integer points of a wavy ellipse, as CSV rows."""
    import numpy as np

    a = np.arange(n) * (2.0 * np.pi / n)
    x = np.rint(1e7 * np.cos(a)).astype(np.int64)
    y = np.rint(8e6 * np.sin(a) + 1e6 * np.sin(5 * a)).astype(np.int64)
    return ("%d,%d\n" * n % tuple(np.column_stack([x, y]).ravel().tolist())).encode()


def test_kill_9_at_several_moments_of_a_large_svg_write(tmp_path: Path) -> None:
    """The old file, byte-identical, after kills during reading, computing and writing."""
    import threading

    (tmp_path / "big.csv").write_bytes(big_curve())
    old = b"<svg>the old drawing</svg>\n"

    def launch(name: str, nice: int = 0) -> subprocess.Popen[bytes]:
        folder = tmp_path / name
        folder.mkdir()
        (folder / "out.svg").write_bytes(old)
        proc = subprocess.Popen(
            cardinal_command() + ["svg", "--closed", "../big.csv", "-o", "out.svg"],
            cwd=folder,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
        )
        if nice:
            os.setpriority(os.PRIO_PROCESS, proc.pid, nice)
        return proc

    runs = {name: launch(name) for name in ("0.2", "0.5", "1.0", "2.0")}
    timers = [threading.Timer(float(name), p.kill) for name, p in runs.items()]
    for timer in timers:
        timer.start()
    # killed as soon as its partial file shows up, in the middle of writing; the
    # niced child leaves this poller the processor (a second try if it was missed)
    for attempt in ("partial", "partial-again"):
        proc = runs[attempt] = launch(attempt, nice=10)
        seen = None
        while proc.poll() is None and seen is None:
            names = os.listdir(tmp_path / attempt)
            seen = next((n for n in names if n.endswith(".cardinal-partial")), None)
            time.sleep(0.0002)
        if seen is not None:
            proc.kill()
            break
    for timer in timers:
        timer.join()
    for p in runs.values():
        p.wait()
    whole = launch("whole")  # the new drawing, in full
    assert whole.wait() == 0
    new = (tmp_path / "whole" / "out.svg").read_bytes()
    assert new.endswith(b"</svg>\n") and new != old
    kept = 0
    for name, p in runs.items():
        out = (tmp_path / name / "out.svg").read_bytes()
        # the contract: the old file or the whole new one, never a part.  A kill can land
        # after the rename and before the exit (a loaded machine stretches that moment):
        # then the run was killed and the new file is there, whole.
        assert out in (old, new), name
        assert p.returncode in (0, -signal.SIGKILL), name
        if p.returncode == 0:
            assert out == new, name
        kept += out == old
        strays = [n for n in os.listdir(tmp_path / name) if n != "out.svg"]
        assert all(PARTIAL.fullmatch(n) for n in strays), strays
    assert seen is not None and proc.returncode == -signal.SIGKILL
    assert sum(p.returncode == -signal.SIGKILL for p in runs.values()) >= 2
    # the kill at 0.2 s lands before any output exists (reading and building take longer)
    assert runs["0.2"].returncode == -signal.SIGKILL and kept >= 1


# --------------------------------------------------------------- -o naming an input


@pytest.mark.parametrize("command", COMMANDS)
@pytest.mark.parametrize("alias", ["same", "dot", "updown", "absolute", "symlink", "hardlink"])
def test_output_naming_an_input_is_refused(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, command: str, alias: str
) -> None:
    monkeypatch.chdir(tmp_path)
    Path("sub").mkdir()
    Path("in.csv").write_bytes(HEXAGON)
    Path("other.csv").write_bytes(HEXAGON)
    output = {
        "same": "in.csv",
        "dot": "./in.csv",
        "updown": "sub/../in.csv",
        "absolute": str(tmp_path / "in.csv"),
        "symlink": "link.csv",
        "hardlink": "hard.csv",
    }[alias]
    if alias == "symlink":
        os.symlink("in.csv", "link.csv")
    if alias == "hardlink":
        os.link("in.csv", "hard.csv")
    before = tree(tmp_path)
    inputs = ["in.csv"] if command == "svg" else ["other.csv", "in.csv"]
    code, out, err = run([command, *inputs, "-o", output])
    assert (code, out, len(err)) == (2, b"", 1), err
    assert err[0].startswith(f"cardinal: {output}: ") and "input" in err[0]
    assert tree(tmp_path) == before


def test_out_dir_target_that_is_an_input_is_refused(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(tmp_path)
    Path("d").mkdir()
    Path("d/h.svg").write_bytes(HEXAGON)  # a CSV file with an unlucky name
    code, _, err = run(["svg", "--input-format", "csv", "--out-dir", "d", "d/h.svg"])
    assert (code, len(err)) == (2, 1)
    assert Path("d/h.svg").read_bytes() == HEXAGON


# ----------------------------------------------------------- --out-dir confinement

ODD_STEMS = [
    "..",
    ".hidden",
    "-rf",
    "a b",
    "ünïcødé ✓",
    "x" * 250,
    "back\\..\\slash",
    "new\nline",
    "semi;colon $(rm -rf)",
    "'quote\"",
]


def test_out_dir_never_writes_outside_whatever_the_input_names(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(tmp_path)
    Path("in").mkdir()
    Path("out").mkdir()
    Path("parent.csv").write_bytes(HEXAGON)
    sources = ["out/../parent.csv"]
    for stem in ODD_STEMS:
        Path("in", f"{stem}.csv").write_bytes(HEXAGON)
        sources.append(f"in/{stem}.csv")
    before = tree(tmp_path)
    code, _, err = run(["svg", "--out-dir", "out", *sources])
    assert (code, err) == (0, [])
    after = tree(tmp_path)
    assert {k: after[k] for k in before} == before
    new = sorted(set(after) - set(before))
    assert len(new) == len(sources)
    for name in new:
        folder, _, file = name.partition("/")
        assert folder == "out" and "/" not in file, name
        assert file.endswith(".svg") and not file.startswith("."), name
        assert len(file.encode()) <= 255 and "\n" not in file and "\\" not in file, name
    # absolute paths, and paths through the parent folder, land in out/ too
    for source in (str(tmp_path / "in" / ".." / "parent.csv"), f"../{tmp_path.name}/parent.csv"):
        (tmp_path / "out" / "parent.svg").unlink()
        code, _, err = run(["svg", "--out-dir", "out", source])
        assert (code, err) == (0, [])
        assert sorted(set(tree(tmp_path)) - set(before)) == new


def test_out_dir_never_writes_through_a_symlink_pointing_outside(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(tmp_path)
    Path("out").mkdir()
    Path("h.csv").write_bytes(HEXAGON)
    Path("precious.txt").write_bytes(b"keep me")
    os.symlink(str(tmp_path / "precious.txt"), "out/h.svg")
    code, _, err = run(["svg", "--out-dir", "out", "h.csv"])
    assert Path("precious.txt").read_bytes() == b"keep me"
    if code == 2:  # refused, and the link left as it was
        assert len(err) == 1 and os.path.islink("out/h.svg"), err
    else:  # or the link itself replaced by the drawing, inside the folder
        assert (code, err) == (0, []) and not os.path.islink("out/h.svg")
        assert Path("out/h.svg").read_bytes().endswith(b"</svg>\n")


# --------------------------------------------------------------------- escaping

HOSTILE = [
    '"><script>alert(1)</script>',
    "]]><script>x</script>",
    "<![CDATA[x]]>",
    "a & b &amp; &lt; &#0;",
    "../../etc/passwd",
    "/absolute/name",
    "nul\x00byte and \x01\x1b[31m control",
    "lone \ud800 surrogate",
    "quotes ' \" `",
    "<!-- comment -->",
    "line\rbreak\r\nend",
    "\ufffe\uffff nonchars",
    "emoji \U0001f600 and bidi \u202e",
]


def controls_replaced(name: str) -> str:
    """``name`` with controls, lone surrogates and format characters as U+FFFD (safe to print).

    The format characters (Unicode category Cf) that reorder or hide text: bidi marks,
    embeddings, overrides and isolates, zero-width characters, the BOM.
    """
    import unicodedata

    def unsafe(c: str) -> bool:
        code = ord(c)
        if code < 0x20 or 0x7F <= code <= 0x9F or 0xD800 <= code <= 0xDFFF:
            return True
        return unicodedata.category(c) == "Cf" and code != 0xAD

    return "".join("\ufffd" if unsafe(c) else c for c in name)


def xml_text(name: str) -> str:
    """``name`` as an XML parser reads it back: invalid chars as U+FFFD, line ends as \\n."""

    def ok(c: int) -> bool:
        return c in (0x9, 0xA, 0xD) or 0x20 <= c <= 0xD7FF or 0xE000 <= c <= 0xFFFD or c >= 0x10000

    text = "".join(ch if ok(ord(ch)) else "\ufffd" for ch in name)
    return text.replace("\r\n", "\n").replace("\r", "\n")


def check_svg(document: bytes, names: list[str]) -> None:
    """No element or attribute but the drawing's; the titles are the names, as text."""
    root = ElementTree.fromstring(document)
    tags = {e.tag for e in root.iter()}
    assert tags <= {f"{SVG}svg", f"{SVG}g", f"{SVG}path", f"{SVG}title"}, tags
    ids = [e.get("id") for e in root.iter() if e.get("id") is not None]
    assert len(ids) == len(set(ids))
    assert all(re.fullmatch(r"[A-Za-z_][A-Za-z0-9_.-]*", i or "") for i in ids), ids
    for e in root.iter():
        for key, value in e.attrib.items():
            # the ways in for a script: event handlers, links, styles with url()
            assert re.fullmatch(r"[a-zA-Z][a-zA-Z-]*", key) and not key.startswith("on"), key
            assert key not in ("href", "style") and "url(" not in value, (key, value)
    titles = [t.text or "" for t in root.iter(f"{SVG}title")]
    # invalid XML characters replaced; the controls may be too (both are safe), and
    # names that become equal are then made unique as any clash is (-2, -3, ...)
    cleaned = unique_names([controls_replaced(n) for n in names])
    assert titles in ([xml_text(n) for n in names], [xml_text(n) for n in cleaned])


def unique_names(names: list[str]) -> list[str]:
    """Names made unique in order: a repeat gets "-2", "-3", ... (the readers' rule)."""
    used: set[str] = set()
    out = []
    for base in names:
        name, k = base, 1
        while name in used:
            k += 1
            name = f"{base}-{k}"
        used.add(name)
        out.append(name)
    return out


def hostile_documents() -> list[tuple[str, bytes, list[str]]]:
    """The hostile names in JSON "name", CSV curve column and GeoJSON properties.name."""
    points = [[0, 0], [1, 2], [2, 0]]
    docs = [
        {"name": n, "points": [[x + 3 * i, y] for x, y in points]} for i, n in enumerate(HOSTILE)
    ]
    as_json = json.dumps(docs).encode()
    # CSV fields never span lines and hold no NUL: those names are JSON's and GeoJSON's only
    csv_names = [n for n in HOSTILE if not re.search("[\x00\r\n]", n) and "\ud800" not in n]
    rows = ["curve,x,y"] + [
        '"' + n.replace('"', '""') + f'",{x + 3 * i},{y}'
        for i, n in enumerate(csv_names)
        for x, y in points
    ]
    as_csv = ("\n".join(rows) + "\n").encode()
    features = [
        {
            "type": "Feature",
            "properties": {"name": n},
            "geometry": {"type": "LineString", "coordinates": [[x + 3 * i, y] for x, y in points]},
        }
        for i, n in enumerate(HOSTILE)
    ]
    as_geojson = json.dumps({"type": "FeatureCollection", "features": features}).encode()
    return [
        ("names.json", as_json, HOSTILE),
        ("names.csv", as_csv, csv_names),
        ("names.geojson", as_geojson, HOSTILE),
    ]


@pytest.mark.parametrize(("file", "data", "names"), hostile_documents(), ids=lambda v: str(v)[:12])
def test_hostile_names_are_text_in_the_svg_and_never_file_names(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, file: str, data: bytes, names: list[str]
) -> None:
    monkeypatch.chdir(tmp_path)
    Path(file).write_bytes(data)
    code, out, err = run(["svg", file])
    assert (code, err) == (0, [])
    check_svg(out, names)
    Path("out").mkdir()
    code, _, err = run(["svg", file, "--out-dir", "out"])
    assert (code, err) == (0, [])
    assert os.listdir("out") == [Path(file).stem + ".svg"]
    assert sorted(os.listdir()) == sorted([file, "out"])
    check_svg((tmp_path / "out" / (Path(file).stem + ".svg")).read_bytes(), names)


ANY_CHAR = st.characters(exclude_categories=[])  # every code point, lone surrogates too


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.lists(st.text(ANY_CHAR, min_size=1, max_size=12), min_size=1, max_size=3, unique=True))
def test_any_name_is_text_in_the_svg(names: list[str]) -> None:
    docs = [{"name": n, "points": [[i, 0], [i + 1, 2], [i + 2, 0]]} for i, n in enumerate(names)]
    code, out, err = run(["svg", "-"], json.dumps(docs).encode())  # ASCII, \u escapes
    assert (code, err) == (0, [])
    check_svg(out, names)


@pytest.mark.parametrize(
    "args",
    [
        ["check", "--format", "json"],
        ["sample", "--format", "csv"],
        ["sample", "--format", "json"],
        ["sample", "--format", "geojson"],
    ],
)
def test_hostile_names_come_back_intact_from_the_other_outputs(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, args: list[str]
) -> None:
    """JSON and CSV outputs escape names so that a peer parser reads them back exactly."""
    import csv
    import io

    monkeypatch.chdir(tmp_path)
    # a lone surrogate and NUL: see the next test
    names = [n for n in HOSTILE if "\ud800" not in n and "\x00" not in n]
    docs = [{"name": n, "points": [[i, 0], [i + 1, 1], [i + 2, 0]]} for i, n in enumerate(names)]
    Path("n.json").write_text(json.dumps(docs), encoding="ascii")
    code, out, err = run([*args, "n.json"])
    assert (code, err) == (0, [])
    if args[0] == "check":
        got = [c["name"] for c in json.loads(out)["curves"]]
    elif args[-1] == "csv":
        rows = list(csv.reader(io.StringIO(out.decode("utf-8"), newline="")))
        got = list(dict.fromkeys(r[0] for r in rows[1:]))
    elif args[-1] == "json":
        got = [c["name"] for c in json.loads(out)]
    else:
        got = [f["properties"]["name"] for f in json.loads(out)["features"]]
    assert got in (names, [controls_replaced(n) for n in names])


@pytest.mark.parametrize(
    ("escape", "command"),
    [("\\ud800", "sample"), ("\\ud800", "check"), ("\\u0000", "sample")],
)
def test_a_name_with_a_lone_surrogate_or_nul_is_replaced_or_refused_with_its_place(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, escape: str, command: str
) -> None:
    monkeypatch.chdir(tmp_path)
    # two curves: sample's CSV then has a curve column
    two = f'[{{"name": "a{escape}b", "points": [[0, 0], [1, 1]]}}, {{"points": [[2, 2], [3, 3]]}}]'
    Path("s.json").write_text(two, encoding="ascii")
    code, out, err = run([command, "s.json"])
    if code == 0:
        assert b"\x00" not in out
        out.decode("utf-8")  # whatever it wrote is UTF-8
    else:
        assert code == 2 and len(err) == 1
        assert err[0].startswith("cardinal: s.json: $[0].name: "), err


@pytest.mark.parametrize(
    "option",
    [
        ["--stroke", 'red" onload="x'],
        ["--stroke", "red;stroke:url(javascript:x)"],
        ["--fill", "url(#x)"],
        ["--fill", "<script>"],
        ["--stroke-width", '1" onload="x'],
        ["--stroke-width", "nan"],
        ["--stroke-width", "-1"],
        ["--width", '100%" onload="x'],
        ["--height", "1e999"],
        ["--width", "0"],
    ],
)
def test_drawing_options_accept_only_valid_values(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, option: list[str]
) -> None:
    monkeypatch.chdir(tmp_path)
    Path("h.csv").write_bytes(HEXAGON)
    code, out, err = run(["svg", "h.csv", "-o", "h.svg", *option])
    assert (code, out, len(err)) == (2, b"", 1), err
    assert err[0].startswith(f"cardinal: {option[0]}: ")
    assert sorted(os.listdir()) == ["h.csv"]


# ------------------------------------------------------------------ determinism

DETERMINISM = [
    ["svg", "--out-dir", "out"],
    ["path", "-o", "out/all.txt"],
    ["sample", "--columns", "segment,s,curvature", "-o", "out/all.csv"],
    ["check", "--format", "json", "-o", "out/all.json"],
]


@pytest.mark.parametrize("args", DETERMINISM, ids=lambda a: a[0])
def test_same_input_same_bytes_in_one_process_and_in_two(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, args: list[str]
) -> None:
    import shutil

    monkeypatch.chdir(tmp_path)
    inputs = []
    data = {".csv", ".tsv", ".txt", ".json", ".geojson"}  # the inputs, not scripts or figures
    for sample in sorted(p for p in SAMPLES.iterdir() if p.is_file() and p.suffix in data):
        Path(sample.name).write_bytes(sample.read_bytes())
        inputs.append(sample.name)
    names = [n for n in HOSTILE if "\ud800" not in n and "\x00" not in n]
    docs = [{"name": n, "points": [[i, 0], [i + 1, 1], [i + 2, 0]]} for i, n in enumerate(names)]
    Path("names.json").write_text(json.dumps(docs), encoding="ascii")
    inputs.append("names.json")
    results = []
    for seed in ("1", "2", None, None):  # two processes (hash seeds differ), then this one twice
        Path("out").mkdir()
        if seed is None:
            assert run([*args, *inputs])[0] == 0
        else:
            env = {**os.environ, "PYTHONHASHSEED": seed}
            proc = subprocess.run(cardinal_command() + args + inputs, env=env, capture_output=True)
            assert proc.returncode == 0, proc.stderr
        results.append(tree(tmp_path / "out"))
        shutil.rmtree("out")
    assert results[0] and all(r == results[0] for r in results[1:])
