"""Failures of every command: bad inputs, usage errors, refused outputs, warnings, processes.

Each bad input must give exit 2, exactly one stderr line ``cardinal: <file>...``
with the reader's message (the strings of ``tests/cli/read/test_readers.py``), no
stdout, no output file, an existing output file untouched and no partial file
left behind.  The process tests run the installed console script.
"""

from __future__ import annotations

import json
import os
import stat
import subprocess
import sys
from pathlib import Path

import pytest
from conftest import SAMPLES, files_in

COMMANDS = ["path", "svg", "sample", "check"]
CARDINAL = Path(sys.executable).parent / "cardinal"

# (file name, content, extra options, the message after "cardinal: ")
BAD_INPUTS = [
    ("pts.csv", b"", [], "pts.csv: empty input"),
    ("pts.csv", b" \n\r\n\t\n", [], "pts.csv: empty input"),
    (
        "pts.csv",
        b"# only a comment\n\n",
        [],
        "pts.csv: no data rows (only comments and blank lines)",
    ),
    ("pts.csv", b"x,y\n", [], "pts.csv:1: header only, no data rows"),
    (
        "pts.csv",
        b"x,y\n1,1\n",
        [],
        "pts.csv:2: curve 'pts' has 1 distinct point; an open curve needs at least 2",
    ),
    (
        "pts.csv",
        b"0,0\n1,1\n0,0\n",
        [],
        "pts.csv:1: curve 'pts' has 2 distinct points; a closed curve needs at least 3",
    ),
    (
        "pts.csv",
        b"0,0\n1,1\n",
        ["--closed"],
        "pts.csv:1: curve 'pts' has 2 distinct points; a closed curve needs at least 3",
    ),
    (  # two points, back and forth: a ring of no area, however often they repeat
        "pts.csv",
        b"0,0\n1,1\n0,0\n1,1\n0,0\n1,1\n",
        ["--closed"],
        "pts.csv:1: curve 'pts' has 2 distinct points; a closed curve needs at least 3",
    ),
    (
        "ring.geojson",
        b'{"type": "Polygon", "coordinates": [[[0, 0], [1, 0], [0, 0], [1, 0], [0, 0]]]}',
        [],
        "ring.geojson: $.coordinates[0]: curve 'ring' has 2 distinct points; a closed curve "
        "needs at least 3",
    ),
    ("pts.csv", b"x,y\n0,0\n1,abc\n", [], "pts.csv:3:2: not a number in column 'y': 'abc'"),
    ("pts.csv", b"0 0\n1 1 \n2 x\n", [], "pts.csv:3:2: not a number in column 2: 'x'"),
    ("pts.csv", b"x,y\n0,0\n1,nan\n", [], "pts.csv:3:2: not a finite number in column 'y': 'nan'"),
    ("pts.csv", b"x,y\n0,0\ninf,1\n", [], "pts.csv:3:1: not a finite number in column 'x': 'inf'"),
    (
        "pts.csv",
        b"x,y\n0,0\n1,-Infinity\n",
        [],
        "pts.csv:3:2: not a finite number in column 'y': '-Infinity'",
    ),
    (
        "pts.csv",
        b"x,y\n0,0\n1,1e400\n",
        [],
        "pts.csv:3:2: number out of range in column 'y': 1e400",
    ),
    ("pts.csv", b"x,y\n0,0\n1,\n", [], "pts.csv:3:2: empty cell in column 'y'"),
    ("pts.csv", b"x,y\n0,0\n1,1,1\n", [], "pts.csv:3: 3 fields, expected 2 as on line 1"),
    ("pts.csv", b"0 0\n1 1\n2\n", [], "pts.csv:3: 1 field, expected 2 as on line 1"),
    ("pts.csv", b"x,y\n0,0\n1\t1\n", [], "pts.csv:3: mixed delimiters: tab here, ',' on line 1"),
    ("pts.csv", b"0 0\n1,1\n", [], "pts.csv:2: mixed delimiters: ',' here, spaces on line 1"),
    ("pts.csv", b"x,y\n0,0\n1,\xff\n", [], "pts.csv:3: not UTF-8 (byte 0xff at offset 10)"),
    ("pts.csv", b"x,y\n0,0\n\xc3(\n", [], "pts.csv:3: not UTF-8 (byte 0xc3 at offset 8)"),
    ("pts.csv", b"x,y\n0,0\n\x00\x01\x02\x03", [], "pts.csv:3: binary data (NUL byte at offset 8)"),
    (
        "pts.csv",
        "x,y\n0,0\n".encode("utf-16"),
        [],
        "pts.csv:1: UTF-16 text (byte order mark); save it as UTF-8",
    ),
    (
        "pts.csv",
        b"x,y\n0,0\n1,1\n",
        ["--tangents", "given"],
        "pts.csv:1: given tangents need 'tx' and 'ty' columns",
    ),
    (
        "pts.csv",
        b"x,y,tx,ty\n0,0,1,0\n1,1,,\n",
        ["--tangents", "given"],
        "pts.csv:3:3: empty cell in column 'tx'",
    ),
    (
        "pts.csv",
        b"x,y,tx,ty\n0,0,1,0\n1,1,1,up\n",
        ["--tangents", "given"],
        "pts.csv:3:4: not a number in column 'ty': 'up'",
    ),
    (
        "pts.csv",
        b"x,y,tension\n0,0,1\n1,1,-0.5\n",
        [],
        "pts.csv:3:3: tension must be >= 0, got -0.5",
    ),
    ("pts.csv", b"x,y,bias\n0,0,0.5\n1,1,1\n", [], "pts.csv:3:3: bias must be in (-1, 1), got 1"),
    (
        "pts.csv",
        b"x,y,bias\n0,0,-1.0\n1,1,0\n",
        [],
        "pts.csv:2:3: bias must be in (-1, 1), got -1.0",
    ),
    (
        "pts.csv",
        b"x,y\n0,0\n1,1\n",
        ["--x", "lon"],
        "pts.csv:1: --x 'lon': no such column (columns 'x', 'y')",
    ),
    # a library error names the curve and its place
    (
        "pts.csv",
        b"x,y\n0,0\n1,1\n2,0\n",
        ["--ends", "paper"],
        "pts.csv:2: curve 'pts': --ends paper needs at least 4 distinct points, got 3",
    ),
    (
        "a.json",
        b'{"name": "arc", "points": [[0,0],[1,1],[2,0]]}',
        ["--ends", "paper"],
        "a.json: $: curve 'arc': --ends paper needs at least 4 distinct points, got 3",
    ),
    ("a.json", b"[[0,0],[1,1]", [], "a.json:1:13: invalid JSON: Expecting ',' delimiter"),
    ("a.json", b"[[0,0],[1,1]] [[2,2]]", [], "a.json:1:15: invalid JSON: Extra data"),
    ("a.json", b"[" * 100_000, [], "a.json:1:65: nested deeper than 64 levels"),
    ("a.json", b"[[0,0],[1,NaN]]", [], "a.json: $[1][1]: not a finite number: NaN"),
    ("a.json", b"[[0,0],[Infinity,1]]", [], "a.json: $[1][0]: not a finite number: Infinity"),
    ("a.json", b"[[0,0],[1,1e400]]", [], "a.json: $[1][1]: number out of range"),
    ("a.json", b'[[0,0],[1,"2"]]', [], "a.json: $[1][1]: expected a number, got a string '2'"),
    ("a.json", b"[[0,0],[1,true]]", [], "a.json: $[1][1]: expected a number, got true"),
    ("a.json", b"[[0,0],[1,1,1]]", [], "a.json: $[1]: expected a point [x, y], got 3 values"),
    (
        "a.json",
        b'{"points": {"x": 1}}',
        [],
        "a.json: $.points: expected an array of points, got an object",
    ),
    (
        "a.json",
        b'{"points": [[0,0],[1,1]], "closed": 1}',
        [],
        "a.json: $.closed: expected true or false, got the number 1",
    ),
    (
        "a.json",
        b'{"points": [[0,0],[1,1]], "tension": [1,-1]}',
        [],
        "a.json: $.tension[1]: tension must be >= 0, got -1",
    ),
    (
        "a.json",
        b"[]",
        [],
        "a.json: $: curve 'a' has 0 distinct points; an open curve needs at least 2",
    ),
    (
        "a.json",
        b'{"points": [[0,0],[1,1]]}',
        ["--tangents", "given"],
        'a.json: $: given tangents need "tangents"',
    ),
    (
        "map.geojson",
        b'{"type": "Point", "coordinates": [0, 0]}',
        [],
        "map.geojson: $: a Point has no curve (use LineString or Polygon)",
    ),
    (
        "map.geojson",
        b'{"type": "LineString"}',
        [],
        'map.geojson: $: no "coordinates" member (an array)',
    ),
    (
        "map.geojson",
        b'{"type": "LineString", "coordinates": []}',
        [],
        "map.geojson: $.coordinates: curve 'map': a LineString with no coordinates",
    ),
    (
        "map.geojson",
        b'{"type": "Feature", "geometry": null}',
        [],
        "map.geojson: $.geometry: curve 'map': no geometry (null), so no coordinates",
    ),
    (
        "map.geojson",
        b'{"type": "FeatureCollection", "features": []}',
        [],
        "map.geojson: $: no curves (an empty collection)",
    ),
    (
        "map.geojson",
        b'{"type": "Polygon", "coordinates": [[[0, 0], [1, 1], [0, 0]]]}',
        [],
        "map.geojson: $.coordinates[0]: curve 'map' has 2 distinct points; "
        "a closed curve needs at least 3",
    ),
    (
        "map.geojson",
        b'{"type": "LineString", "coordinates": [[0, 0], [1, 1]]}',
        ["--tangents", "given"],
        'map.geojson: $: GeoJSON has no given tangents (use CSV tx, ty or JSON "tangents")',
    ),
]


def bad_id(case: tuple) -> str:
    name, data, options, _ = case
    return f"{name}:{data[:12]!r}:{' '.join(options)}"


def output_options(command: str, folder: Path) -> list[str]:
    return ["--out-dir", str(folder / "out")] if command == "svg" else ["-o", "out.txt"]


@pytest.mark.parametrize("command", COMMANDS)
@pytest.mark.parametrize("case", BAD_INPUTS, ids=[bad_id(c) for c in BAD_INPUTS])
def test_bad_input_is_one_line_exit_2_and_nothing_written(
    cli, tmp_path, monkeypatch, command, case
):
    name, data, options, message = case
    monkeypatch.chdir(tmp_path)
    (tmp_path / name).write_bytes(data)
    (tmp_path / "out").mkdir()
    (tmp_path / "out" / "pts.svg").write_text("old")
    (tmp_path / "out.txt").write_text("old")
    before = files_in(tmp_path)
    run = cli(command, name, *options, *output_options(command, tmp_path))
    assert (run.code, run.out, run.err) == (2, b"", [f"cardinal: {message}"])
    assert files_in(tmp_path) == before and files_in(tmp_path / "out") == ["pts.svg"]
    assert (tmp_path / "out.txt").read_text() == "old"
    assert (tmp_path / "out" / "pts.svg").read_text() == "old"


@pytest.mark.parametrize("command", COMMANDS)
@pytest.mark.parametrize(
    ("data", "message"),
    [
        (b"", "<stdin>: empty input"),
        (b"x,y\n0,0\n1,abc\n", "<stdin>:3:2: not a number in column 'y': 'abc'"),
        (b"[[0,0],[1,NaN]]", "<stdin>: $[1][1]: not a finite number: NaN"),
        (
            b"x,y\n1,1\n",
            "<stdin>:2: curve 'stdin' has 1 distinct point; an open curve needs at least 2",
        ),
    ],
)
def test_bad_stdin_is_named_stdin(cli, command, data, message):
    run = cli(command, stdin=data)
    assert (run.code, run.out, run.err) == (2, b"", [f"cardinal: {message}"])


@pytest.mark.parametrize("command", COMMANDS)
def test_unreadable_inputs(cli, tmp_path, command):
    missing, folder = tmp_path / "missing.csv", tmp_path / "folder.csv"
    folder.mkdir()
    for source, why in [(missing, "No such file or directory"), (folder, "Is a directory")]:
        run = cli(command, str(source))
        assert (run.code, run.out, run.err) == (2, b"", [f"cardinal: {source}: cannot read: {why}"])


@pytest.mark.parametrize("command", ["path", "sample", "check"])
def test_every_bad_input_of_a_batch_is_reported_and_nothing_written(cli, tmp_path, command):
    (tmp_path / "empty.csv").write_bytes(b"")
    (tmp_path / "nan.json").write_bytes(b"[[0,0],[1,NaN]]")
    good = str(SAMPLES / "hexagon.csv")
    target = tmp_path / "all.txt"
    run = cli(command, good, str(tmp_path / "empty.csv"), good, str(tmp_path / "nan.json"),
              "-o", str(target))  # fmt: skip
    assert (run.code, run.out) == (2, b"")
    assert run.err == [
        f"cardinal: {tmp_path / 'empty.csv'}: empty input",
        f"cardinal: {tmp_path / 'nan.json'}: $[1][1]: not a finite number: NaN",
    ]
    assert files_in(tmp_path) == ["empty.csv", "nan.json"]


# ----------------------------------------------------------------------------- outputs


@pytest.mark.parametrize("command", COMMANDS)
def test_output_naming_an_input_is_refused(cli, tmp_path, monkeypatch, command):
    monkeypatch.chdir(tmp_path)
    original = (SAMPLES / "hexagon.csv").read_bytes()
    (tmp_path / "h.csv").write_bytes(original)
    (tmp_path / "alias.csv").symlink_to(tmp_path / "h.csv")
    for given in ["h.csv", "./h.csv", str(tmp_path / "h.csv"), "alias.csv"]:
        run = cli(command, "h.csv", str(SAMPLES / "wave.txt"), "-o", given) if command != "svg" \
            else cli(command, "h.csv", "-o", given)  # fmt: skip
        assert (run.code, run.out) == (2, b"")
        assert run.err == [f"cardinal: {given}: refusing to overwrite an input file"]
        assert (tmp_path / "h.csv").read_bytes() == original
    assert files_in(tmp_path) == ["alias.csv", "h.csv"]


@pytest.mark.parametrize("command", ["path", "sample", "check"])
def test_output_into_a_missing_folder(cli, tmp_path, command):
    target = tmp_path / "no" / "out.txt"
    run = cli(command, str(SAMPLES / "hexagon.csv"), "-o", str(target))
    assert (run.code, run.out) == (2, b"")
    assert run.err == [f"cardinal: {target}: cannot write: No such file or directory"]
    assert files_in(tmp_path) == []


@pytest.mark.parametrize("command", ["path", "sample", "check"])
def test_output_file_is_replaced_whole(cli, tmp_path, command):
    target = tmp_path / "out.txt"
    target.write_text("old and longer than the new content " * 1000)
    run = cli(command, str(SAMPLES / "hexagon.csv"), "-o", str(target))
    assert (run.code, run.out, run.err) == (0, b"", [])
    assert target.read_bytes() == cli(command, str(SAMPLES / "hexagon.csv")).out
    assert files_in(tmp_path) == ["out.txt"]


def test_output_to_a_fifo_writes_into_it(cli, tmp_path):
    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    reader = os.open(fifo, os.O_RDONLY | os.O_NONBLOCK)  # a reader, so opening to write succeeds
    try:
        run = cli("path", str(SAMPLES / "hexagon.csv"), "-o", str(fifo))
        assert run.code == 0
        assert stat.S_ISFIFO(os.stat(fifo).st_mode), "the FIFO was replaced by a regular file"
        assert os.read(reader, 1 << 16) == cli("path", str(SAMPLES / "hexagon.csv")).out
    finally:
        os.close(reader)


def test_output_through_a_symlink_updates_its_target(cli, tmp_path):
    (tmp_path / "real.txt").write_text("old")
    (tmp_path / "link.txt").symlink_to("real.txt")
    run = cli("path", str(SAMPLES / "hexagon.csv"), "-o", str(tmp_path / "link.txt"))
    assert run.code == 0
    assert (tmp_path / "link.txt").is_symlink()
    assert (tmp_path / "real.txt").read_bytes() == cli("path", str(SAMPLES / "hexagon.csv")).out


# ----------------------------------------------------------------------------- usage


@pytest.mark.parametrize("command", COMMANDS)
@pytest.mark.parametrize(
    ("options", "option"),
    [
        (["--tension", "-1"], "--tension"),
        (["--bias-value", "1"], "--bias-value"),
        (["--bias-value", "-1"], "--bias-value"),
        (["--tangents", "smooth"], "--tangents"),
        (["--bias", "auto"], "--bias"),
        (["--ends", "open"], "--ends"),
        (["--input-format", "yaml"], "--input-format"),
        (["--tension", "two"], "--tension"),
        (["--tension", "nan"], "--tension"),  # NaN passes every range test: refused by name
        (["--tension", "inf"], "--tension"),
        (["--bias-value", "nan"], "--bias-value"),
    ],
)
def test_option_values_out_of_range_are_one_line_usage_errors(
    cli, tmp_path, command, options, option
):
    target = tmp_path / "out.txt"
    extra = ["--out-dir", str(tmp_path)] if command == "svg" else ["-o", str(target)]
    run = cli(command, str(SAMPLES / "hexagon.csv"), *options, *extra)
    assert (run.code, run.out) == (2, b"")
    (line,) = run.err
    assert line.startswith(f"cardinal: {option}: ") and "\n" not in line, line
    assert line.endswith(f"(see cardinal {command} --help)")
    assert files_in(tmp_path) == []


@pytest.mark.parametrize(
    ("options", "line"),
    [
        (["--tension", "abc"], "--tension: 'abc' is not a number"),
        (["--tension", "-1"], "--tension: -1.0 is not in the range x>=0"),
        (["--tension", "NaN"], "--tension: 'NaN' is not a finite number"),
        (["--tension", "-inf"], "--tension: -inf is not in the range x>=0"),
        (["--bias-value", "nan"], "--bias-value: 'nan' is not a finite number"),
        (["--precision", "1.5"], "--precision: '1.5' is not a whole number"),
        (["--bias", "auto"], "--bias: 'auto' is not one of 'natural', 'none', 'manual'"),
        (["--colour", "red"], "no such option '--colour'; did you mean '--closed'?"),
    ],
)
def test_usage_errors_say_the_option_and_the_problem(cli, options, line):
    run = cli("path", str(SAMPLES / "hexagon.csv"), *options)
    assert (run.code, run.out) == (2, b"")
    assert run.err == [f"cardinal: {line} (see cardinal path --help)"]


@pytest.mark.parametrize("command", ["path", "svg", "sample"])
def test_precision_range(cli, command):
    for bad in ["-1", "18", "x"]:
        run = cli(command, str(SAMPLES / "hexagon.csv"), "--precision", bad)
        assert run.code == 2 and len(run.err) == 1
        assert run.err[0].startswith("cardinal: --precision: ")


def test_unknown_option_and_command(cli):
    run = cli("path", "--colour", "red")
    assert run.code == 2 and len(run.err) == 1
    assert run.err[0].startswith("cardinal: no such option '--colour'")
    plot = cli("plot")
    assert plot.code == 2
    assert plot.err == ["cardinal: no such command 'plot' (see cardinal --help)"]


# ----------------------------------------------------------------------------- warnings


@pytest.mark.parametrize("command", COMMANDS)
def test_dropped_points_warn_on_stderr_and_quiet_silences(cli, tmp_path, command):
    source = str(SAMPLES / "repeated.csv")
    extra = ["--out-dir", str(tmp_path)] if command == "svg" else []
    loud = cli(command, source, *extra)
    assert loud.code == 0
    assert loud.err == [
        f"cardinal: warning: {source}: curve 'repeated': dropped 2 repeated point(s)"
    ]
    assert b"warning" not in loud.out
    quiet = cli(command, source, "-q", *extra)
    assert (quiet.code, quiet.err, quiet.out) == (0, [], loud.out)


def test_a_warning_names_each_curve(cli):
    doc = [
        {"name": "a", "points": [[0, 0], [0, 0], [1, 1]]},
        {"name": "b", "points": [[0, 0], [1, 1]]},
        {"name": "c", "points": [[0, 0], [1, 1], [1, 1], [1, 1], [2, 0]]},
    ]
    run = cli("path", stdin=json.dumps(doc))
    assert run.err == [
        "cardinal: warning: <stdin>: curve 'a': dropped 1 repeated point(s)",
        "cardinal: warning: <stdin>: curve 'c': dropped 2 repeated point(s)",
    ]


# ----------------------------------------------------------------------------- help and version


# every option whose default a user can get, and the words that state it
DEFAULTS = {
    "all": {
        "--tangents": "catmull-rom",
        "--bias": "natural",
        "--bias-value": "0",
        "--tension": "2 for natural, 1 for none and manual",
        "--closed / --open": "what the input says",
        "--ends": "parabola",
        "--input-format": "auto",
        "--x": "lon",
        "--y": "lat",
        "-o, --output": "stdout",
    },
    "svg": {
        "--precision": "1e-4 of the extent",
        "--y-down / --y-up": "--y-up",
        "--out-dir": "created when missing",
        "--stroke": "black",
        "--fill": "none",
        "--stroke-width": "1/500",
        "--width": "800",
        "--height": "800",
        "--show": "none",
        "--compare": "none",
    },
    "path": {"--precision": "1e-4 of the extent", "--y-down / --y-up": "--y-up"},
    "sample": {
        "--precision": "a tenth of --tolerance",
        "--per-segment": "16",
        "--format": "csv",
        "--columns": "x,y only",
    },
    "check": {"--format": "text", "--require": "nothing"},
}


def help_entries(text: str) -> dict[str, str]:
    """Option -> its help entry (the row and its continuation lines), whitespace folded."""
    import re

    entries: dict[str, list[str]] = {}
    current = None
    for line in text.split("Options:", 1)[1].split("Example:", 1)[0].splitlines():
        row = re.match(r"  ((?:-[a-zA-Z], )?--[a-z-]+(?: / --[a-z-]+)?)\b", line)
        if row:
            current = row[1]
            entries[current] = [line[row.end() :]]
        elif current:
            entries[current].append(line)
    return {k: " ".join(" ".join(v).split()) for k, v in entries.items()}


@pytest.mark.parametrize("command", COMMANDS)
def test_help_states_every_default(cli, command):
    entries = help_entries(cli(command, "--help").text)
    for option, words in {**DEFAULTS["all"], **DEFAULTS[command]}.items():
        entry = entries[option.strip()]
        assert "default:" in entry and words in entry, (option, entry)


def test_help_of_svg_lists_every_overlay(cli):
    from cli.write.overlays import OVERLAYS

    text = " ".join(cli("svg", "--help").text.split())
    for name in OVERLAYS:
        assert name in text.split("--show LIST", 1)[1].split("--compare", 1)[0], name


@pytest.mark.parametrize("command", COMMANDS)
def test_help_has_a_runnable_example(cli, command):
    run = cli(command, "--help")
    assert run.code == 0
    text = run.text
    assert "Example:" in text
    example = text.split("Example:", 1)[1].strip().splitlines()[0].strip()
    assert f"cardinal {command}" in example
    for option in ["--tangents", "--bias", "--tension", "--closed / --open", "--ends", "-q"]:
        assert option in text


def test_version(cli):
    run = cli("--version")
    assert (run.code, run.text) == (0, "cardinal, version 0.1.0\n")


# ----------------------------------------------------------------------------- processes


needs_script = pytest.mark.skipif(
    not CARDINAL.exists(), reason="the cardinal script is not installed"
)


def process(args: list[str], cwd: Path, stdin: bytes = b"") -> subprocess.CompletedProcess:
    env = {**os.environ, "PATH": f"{CARDINAL.parent}{os.pathsep}{os.environ.get('PATH', '')}"}
    return subprocess.run(args, cwd=cwd, input=stdin, capture_output=True, env=env, timeout=60)


@needs_script
def test_examples_of_the_help_run_in_a_shell(tmp_path):
    """Each command's --help example, as printed, from an empty folder: no sample needed."""
    for command in ("svg", "path", "sample", "check"):
        help_text = process([str(CARDINAL), command, "--help"], tmp_path).stdout.decode()
        example = help_text.split("Example:\n", 1)[1].strip()
        assert example.startswith("printf ") and "samples/" not in example, example
        done = process(["sh", "-c", example], tmp_path)
        assert (done.returncode, done.stderr) == (0, b""), (command, done.stderr)
        assert done.stdout or command == "svg"
    assert files_in(tmp_path) == ["square.svg"]
    assert (tmp_path / "square.svg").read_bytes().startswith(b"<?xml")


@needs_script
def test_a_real_process_bad_input_one_line_and_no_traceback(tmp_path):
    (tmp_path / "bad.csv").write_bytes(b"x,y\n0,0\n1,oops\n")
    done = process([str(CARDINAL), "svg", "bad.csv", "-o", "bad.svg"], tmp_path)
    assert done.returncode == 2 and done.stdout == b""
    assert done.stderr == b"cardinal: bad.csv:3:2: not a number in column 'y': 'oops'\n"
    assert files_in(tmp_path) == ["bad.csv"]
    ok = process([str(CARDINAL), "path"], tmp_path, stdin=b"0,0\n1,1\n")
    assert (ok.returncode, ok.stdout, ok.stderr) == (
        0,
        b"M0,0C0.3333,-0.3333 0.6667,-0.6667 1,-1\n",
        b"",
    )


def many_curves(count: int = 300, points: int = 40) -> bytes:
    """``count`` closed wavy curves in one CSV (a ``curve`` column): every output is large."""
    import numpy as np

    a = np.arange(points) * (2 * np.pi / points)
    rows = [
        f"c{j},{10 * j + (3 + 0.3 * np.sin(5 * t)) * np.cos(t):.6f},{3 * np.sin(t):.6f}"
        for j in range(count)
        for t in a
    ]
    return ("curve,x,y\n" + "\n".join(rows) + "\n").encode()


PIPED = [
    ["path"],
    ["svg"],
    ["sample"],
    ["sample", "--format", "json"],
    ["sample", "--format", "geojson"],
    ["sample", "--format", "wkt"],
    ["check"],
    ["check", "--format", "json"],
]


@needs_script
@pytest.mark.parametrize("args", PIPED, ids=" ".join)
def test_a_closed_pipe_stops_quietly_with_exit_0(tmp_path, args):
    """``cardinal ... | head -c 10`` under ``set -o pipefail``: no message, the pipeline is 0."""
    (tmp_path / "many.csv").write_bytes(many_curves())
    script = f"set -o pipefail; {CARDINAL} {' '.join(args)} many.csv | head -c 10"
    done = subprocess.run(["bash", "-c", script], cwd=tmp_path, capture_output=True, timeout=120)
    assert (done.returncode, done.stderr) == (0, b""), done.stderr
    assert len(done.stdout) == 10
    # the output is far larger than a pipe's buffer: the write did meet the closed pipe
    full = subprocess.run([str(CARDINAL), *args, "many.csv"], cwd=tmp_path, capture_output=True)
    assert full.returncode == 0 and len(full.stdout) > 1 << 17  # 128 KiB: two pipe buffers
    assert full.stdout.startswith(done.stdout)


@needs_script
def test_o_dev_stdout_on_a_pipe_writes_to_the_pipe(tmp_path):
    """/dev/stdout on a pipe resolves to no file: it is opened by its own name."""
    (tmp_path / "many.csv").write_bytes(many_curves())
    script = f"set -o pipefail; {CARDINAL} path many.csv -o /dev/stdout | cat > out.txt"
    done = subprocess.run(["bash", "-c", script], cwd=tmp_path, capture_output=True, timeout=120)
    assert (done.returncode, done.stderr) == (0, b"")
    full = subprocess.run([str(CARDINAL), "path", "many.csv"], cwd=tmp_path, capture_output=True)
    assert (tmp_path / "out.txt").read_bytes() == full.stdout
    script = f"set -o pipefail; {CARDINAL} sample many.csv -o /dev/stdout | head -c 5"
    done = subprocess.run(["bash", "-c", script], cwd=tmp_path, capture_output=True, timeout=120)
    assert (done.returncode, done.stderr, done.stdout) == (0, b"", b"curve")


@needs_script
@pytest.mark.parametrize("args", [["--help"], ["sample", "--help"], ["--version"]], ids=" ".join)
def test_clicks_own_output_into_a_closed_pipe_is_exit_0(tmp_path, args):
    """click exits 1 when its help meets a closed pipe; here that is exit 0 like the rest."""
    script = f"set -o pipefail; {CARDINAL} {' '.join(args)} | head -c 1"
    for _ in range(3):
        done = subprocess.run(["bash", "-c", script], cwd=tmp_path, capture_output=True)
        assert (done.returncode, done.stderr, len(done.stdout)) == (0, b"", 1)


@needs_script
def test_o_dev_stdout_redirected_to_a_file_adds_to_it(tmp_path):
    """Not a rename over the shell's file: what the others wrote there stays."""
    script = (
        f"{{ echo head; {CARDINAL} path {SAMPLES / 'hexagon.csv'} -o /dev/stdout; echo tail; }}"
    )
    done = subprocess.run(["bash", "-c", script + " > out.txt"], cwd=tmp_path, capture_output=True)
    assert (done.returncode, done.stderr) == (0, b"")
    lines = (tmp_path / "out.txt").read_text().splitlines()
    assert lines[0] == "head" and lines[1].startswith("M0,0") and lines[2:] == ["tail"]


@needs_script
def test_a_closed_stdout_is_one_line(tmp_path):
    script = f"{CARDINAL} path {SAMPLES / 'hexagon.csv'} >&-"
    done = subprocess.run(["bash", "-c", script], cwd=tmp_path, capture_output=True)
    assert (done.returncode, done.stderr) == (
        2,
        b"cardinal: stdout is closed; name a file with -o\n",
    )


@needs_script
def test_a_closed_fifo_named_by_o_stops_quietly_too(tmp_path):
    (tmp_path / "many.csv").write_bytes(many_curves())
    os.mkfifo(tmp_path / "fifo")
    script = f"head -c 5 fifo > head.txt & {CARDINAL} sample many.csv -o fifo; echo $? > rc; wait"
    done = subprocess.run(["bash", "-c", script], cwd=tmp_path, capture_output=True, timeout=120)
    assert done.stderr == b"" and (tmp_path / "rc").read_text() == "0\n"
    assert (tmp_path / "head.txt").read_bytes() == b"curve"  # several curves: a curve column


@pytest.mark.parametrize(
    ("command", "sample", "allowed"),
    [("path", "hexagon.csv", set()), ("sample", "zigzag.csv", set()),
     ("sample", "hexagon.csv", {"shapely"}),  # GEOS: is each written ring still simple?
     ("svg", "hexagon.csv", {"svgwrite"}), ("check", "hexagon.csv", {"shapely"})],
)  # fmt: skip
def test_a_command_imports_only_what_it_uses(tmp_path, command, sample, allowed):
    code = (
        "import sys\n"
        "from cli.main import cardinal\n"
        f"args = [{command!r}, {str(SAMPLES / sample)!r}, '-o', 'out']\n"
        "try:\n    cardinal(args, prog_name='cardinal')\n"
        "except SystemExit as exc:\n    assert exc.code == 0, exc.code\n"
        "print(' '.join(m for m in ('svgwrite', 'shapely', 'scipy') if m in sys.modules))\n"
    )
    done = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, capture_output=True,
                          timeout=60)  # fmt: skip
    assert done.returncode == 0, done.stderr
    assert set(done.stdout.decode().split()) == allowed


def test_a_failed_write_leaves_the_old_file_and_no_partial_file(cli, tmp_path, monkeypatch):
    from cli import output

    target = tmp_path / "out.txt"
    target.write_text("old")

    def refuse(src: object, dst: object, **kwargs: object) -> None:
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(output.os, "replace", refuse)
    run = cli("path", str(SAMPLES / "hexagon.csv"), "-o", str(target))
    monkeypatch.undo()
    assert (run.code, run.out) == (2, b"")
    assert run.err == [f"cardinal: {target}: cannot write: No space left on device"]
    assert files_in(tmp_path) == ["out.txt"] and target.read_text() == "old"


def on_a_terminal(args: list[str], cwd: Path, typed: bytes) -> tuple[int, bytes, bytes]:
    """Run ``args`` with a pseudo-terminal on stdin, type ``typed`` and Ctrl-D."""
    import pty

    primary, secondary = pty.openpty()
    proc = subprocess.Popen(
        args, stdin=secondary, stdout=subprocess.PIPE, stderr=subprocess.PIPE, cwd=cwd
    )
    os.close(secondary)
    os.write(primary, typed + b"\x04")  # Ctrl-D at the start of a line: end of input
    out, err = proc.communicate(timeout=60)
    os.close(primary)
    return proc.returncode, out, err


@needs_script
def test_a_terminal_on_stdin_gets_a_hint(tmp_path):
    """With no input and a terminal on stdin, one line says what the command waits for."""
    code, out, err = on_a_terminal([str(CARDINAL), "path"], tmp_path, b"0,0\n1,1\n2,0\n")
    assert code == 0 and out.startswith(b"M0,0")
    assert err == b"cardinal: reading points from stdin; Ctrl-D to end\n"
    # not with -q, and never when stdin is a pipe
    code, out, err = on_a_terminal([str(CARDINAL), "path", "-q"], tmp_path, b"0,0\n1,1\n")
    assert (code, err) == (0, b"") and out.startswith(b"M0,0")
    piped = process([str(CARDINAL), "path"], tmp_path, stdin=b"0,0\n1,1\n")
    assert (piped.returncode, piped.stderr) == (0, b"")


@needs_script
def test_shell_completion(tmp_path):
    env = {"_CARDINAL_COMPLETE": "bash_source"}
    source = subprocess.run([str(CARDINAL)], env={**os.environ, **env}, capture_output=True)
    assert source.returncode == 0 and b"_cardinal_completion()" in source.stdout
    env = {"_CARDINAL_COMPLETE": "bash_complete", "COMP_WORDS": "cardinal sa", "COMP_CWORD": "1"}
    done = subprocess.run([str(CARDINAL)], env={**os.environ, **env}, capture_output=True)
    assert done.stdout.decode().split() == ["plain,sample"]


@needs_script
@pytest.mark.parametrize(
    ("words", "kind"),
    [
        ("cardinal path sam", "file"),
        ("cardinal sample a.csv sam", "file"),
        ("cardinal svg -o fig", "file"),
        ("cardinal check --output rep", "file"),
        ("cardinal svg a.csv --out-dir fig", "dir"),
    ],
)
def test_shell_completion_offers_file_names_for_paths(tmp_path, words, kind):
    """click's protocol: ``file`` (or ``dir``) tells the shell to complete names itself."""
    for shell in ("bash", "zsh"):
        env = {
            "_CARDINAL_COMPLETE": f"{shell}_complete",
            "COMP_WORDS": words,
            "COMP_CWORD": str(len(words.split()) - 1),
        }
        done = subprocess.run(
            [str(CARDINAL)], env={**os.environ, **env}, capture_output=True, cwd=tmp_path
        )
        lines = done.stdout.decode().split("\n" if shell == "zsh" else None)
        word = words.split()[-1]
        assert lines[:2] == ([kind, word] if shell == "zsh" else [f"{kind},{word}"]), lines


# ----------------------------------------------------------------------------- options


def test_bias_value_alone_implies_manual(cli):
    source = str(SAMPLES / "hexagon.csv")
    implied = cli("path", source, "--bias-value", "0.5")
    manual = cli("path", source, "--bias", "manual", "--bias-value", "0.5")
    assert (implied.code, implied.err) == (0, []) and implied.out == manual.out
    assert implied.out != cli("path", source).out != cli("path", source, "--bias", "manual").out


@pytest.mark.parametrize("command", COMMANDS)
@pytest.mark.parametrize("bias", ["natural", "none"])
def test_bias_value_with_another_bias_is_a_usage_error(cli, tmp_path, command, bias):
    extra = ["--out-dir", str(tmp_path)] if command == "svg" else ["-o", str(tmp_path / "o")]
    run = cli(command, str(SAMPLES / "hexagon.csv"), "--bias", bias, "--bias-value", "0.5", *extra)
    assert (run.code, run.out) == (2, b"")
    assert run.err == [
        f"cardinal: --bias-value 0.5 has no effect with --bias {bias}; "
        "use --bias manual (or leave --bias out)"
    ]
    assert files_in(tmp_path) == []


@pytest.mark.parametrize("flag", ["--x", "--y"])
@pytest.mark.parametrize("name", ["pentagram.json", "iceland.geojson"])
def test_x_or_y_with_a_json_input_is_refused(cli, flag, name):
    """They name CSV columns: with JSON they could not take effect."""
    source = str(SAMPLES / name)
    run = cli("path", source, flag, "2")
    assert (run.code, run.out) == (2, b"")
    assert run.err == [f"cardinal: {source}: {flag} names a CSV column; this input is JSON"]
    assert cli("path", str(SAMPLES / "hexagon.csv"), flag, "2").code == 0


def test_paper_ends_with_closed_is_a_usage_error(cli):
    source = str(SAMPLES / "spiral.tsv")
    run = cli("path", source, "--closed", "--ends", "paper")
    assert (run.code, run.out) == (2, b"")
    assert run.err == [
        "cardinal: --ends paper has no effect with --closed (closed curves have no ends)"
    ]
    assert cli("path", source, "--open", "--ends", "paper").code == 0


def test_stdin_named_twice_is_a_usage_error(cli):
    run = cli("path", "-", "-", stdin=(SAMPLES / "hexagon.csv").read_text())
    assert (run.code, run.out) == (2, b"")
    assert run.err == ["cardinal: stdin (-) can be read only once; name it once"]


def test_an_empty_out_dir_is_a_usage_error(cli, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    run = cli("svg", str(SAMPLES / "hexagon.csv"), "--out-dir", "")
    assert (run.code, run.out) == (2, b"")
    assert run.err == ["cardinal: --out-dir: an empty folder name (use . for this folder)"]
    assert files_in(tmp_path) == []


def test_a_replaced_file_keeps_its_permissions(cli, tmp_path):
    target = tmp_path / "private.txt"
    target.write_text("old")
    target.chmod(0o600)
    run = cli("path", str(SAMPLES / "hexagon.csv"), "-o", str(target))
    assert (run.code, run.err) == (0, [])
    assert stat.S_IMODE(target.stat().st_mode) == 0o600 and target.read_text().startswith("M")


def test_a_file_we_may_not_write_is_not_replaced(cli, tmp_path, monkeypatch):
    """As a shell's > refuses it (root may write anything, so the check is what is tested)."""
    from cli import output

    target = tmp_path / "locked.txt"
    target.write_text("old")
    monkeypatch.setattr(output.os, "access", lambda path, mode, **kwargs: False)
    run = cli("path", str(SAMPLES / "hexagon.csv"), "-o", str(target))
    monkeypatch.undo()
    assert (run.code, run.out) == (2, b"")
    assert run.err == [f"cardinal: {target}: cannot write: Permission denied"]
    assert target.read_text() == "old" and files_in(tmp_path) == ["locked.txt"]


def test_bias_value_reaches_a_manual_comparison(cli):
    """``--compare manual`` draws with ``--bias-value``: there it does take effect."""
    source = str(SAMPLES / "hexagon.csv")
    half = cli("svg", source, "--bias-value", "0.5", "--bias", "natural", "--compare", "manual")
    zero = cli("svg", source, "--compare", "manual")
    assert (half.code, half.err) == (0, []) and half.out != zero.out
    # without --bias the main curve stays natural: the comparison is not with itself
    assert cli("svg", source, "--bias-value", "0.5", "--compare", "manual").out == half.out


def test_a_precision_that_shows_the_drawing_as_a_point_is_said(cli):
    tiny = "0,0\n1e-30,1e-30\n2e-30,0\n"
    run = cli("path", "--precision", "17", "-", stdin=tiny)
    assert run.code == 0 and run.out == b"M0,0Q0,0 0,0Q0,0 0,0\n"
    assert run.err == ["cardinal: warning: <stdin>: the drawing's extent 2e-30 is below what 17 "
                       "decimals show: it may be written as a point (scale the input)"]  # fmt: skip
    small = cli("svg", "--precision", "0", "-", stdin="0,0\n0.1,0.1\n0.2,0\n")
    assert small.code == 0 and small.err[0].endswith(
        "may be written as a point (raise --precision)"
    )
    assert cli("path", "--precision", "1", "-", stdin="0,0\n0.1,0.1\n0.2,0\n").err == []
    assert cli("path", "-q", "--precision", "17", "-", stdin=tiny).err == []
    # sample says it of the curve, and 17 decimals are the most: scale the input
    sample = cli("sample", "--precision", "17", "-", stdin=tiny)
    assert sample.code == 2 and sample.err == [
        "cardinal: <stdin>:1: curve 'stdin': only 1 distinct point at 17 decimals; scale the input"
    ]
