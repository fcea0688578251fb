"""The progress line: on a terminal's stderr only, wiped at the end, never with -q or a pipe."""

from __future__ import annotations

import fcntl
import os
import pty
import select
import struct
import subprocess
import sys
import termios
import time
from pathlib import Path

import numpy as np
import pytest

CARDINAL = str(Path(sys.executable).parent / "cardinal")


@pytest.fixture(scope="module")
def scribble(tmp_path_factory: pytest.TempPathFactory) -> Path:
    rng = np.random.default_rng(2)
    a = np.sort(rng.uniform(0, 2 * np.pi, 20_000))
    r = 1000 * (1 + 0.05 * np.sin(7 * a) + 0.01 * rng.normal(size=a.size))
    path = tmp_path_factory.mktemp("progress") / "scribble.csv"
    np.savetxt(
        path,
        np.c_[r * np.cos(a), r * np.sin(a)],
        delimiter=",",
        header="x,y",
        comments="",
        fmt="%.4f",
    )
    return path


def on_a_terminal(args: list[str], out: Path, columns: int = 0) -> tuple[int, bytes]:
    """Run with stderr on a pseudo-terminal (``columns`` wide); what the terminal received."""
    master, slave = pty.openpty()
    if columns:
        fcntl.ioctl(slave, termios.TIOCSWINSZ, struct.pack("HHHH", 24, columns, 0, 0))
    env = {**os.environ, "CARDINAL_PROGRESS_DELAY": "0"}
    with open(out, "wb") as stdout:
        proc = subprocess.Popen([CARDINAL, *args], stdin=subprocess.DEVNULL, stdout=stdout,
                                stderr=slave, env=env)  # fmt: skip
    os.close(slave)
    seen = b""
    while True:
        ready, _, _ = select.select([master], [], [], 60)
        if not ready:
            break
        try:
            chunk = os.read(master, 4096)
        except OSError:  # the child closed its end
            break
        if not chunk:
            break
        seen += chunk
    os.close(master)
    return proc.wait(timeout=60), seen


def test_a_long_check_shows_one_line_and_wipes_it(scribble, tmp_path):
    code, seen = on_a_terminal(
        ["check", "--simplify", "1", "--closed", str(scribble)], tmp_path / "r.txt"
    )
    assert code == 0
    assert b"\rcardinal: " in seen and b" s)" in seen
    assert b"scribble.csv: " in seen  # what it is doing
    assert seen.endswith(b"\r\x1b[K")  # wiped: the terminal keeps nothing of it
    assert b"\n" not in seen  # one line, redrawn in place
    assert (tmp_path / "r.txt").read_text().startswith("scribble")  # the report is untouched


def test_simplifying_is_said_once_reading_is_done(scribble, tmp_path):
    """The line says what is being done: "reading, simplifying" while reading, then
    "simplifying" alone (it said reading for the whole of a long simplification)."""
    code, seen = on_a_terminal(
        ["path", "--simplify", "0.5", "--closed", str(scribble)], tmp_path / "p.txt"
    )
    assert code == 0
    drawn = [d for d in seen.split(b"\r") if b"scribble.csv: " in d]
    assert drawn and b"scribble.csv: simplifying (" in drawn[-1]
    assert not any(b"reading" in d for d in drawn[drawn.index(next(
        d for d in drawn if b": simplifying (" in d)):])  # fmt: skip


def test_an_svg_with_overlays_says_it_is_drawing_before_it_writes(scribble, tmp_path):
    """``--show intersections`` searches the crossings while the document is made: the line
    names the input and says so, and says "writing" only after."""
    code, seen = on_a_terminal(
        ["svg", "--show", "intersections", "--closed", str(scribble)], tmp_path / "s.svg"
    )
    assert code == 0
    assert b"scribble.csv: drawing" in seen
    drawn = seen.split(b"\r")
    first = [k for k, d in enumerate(drawn) if b"drawing" in d]
    last = [k for k, d in enumerate(drawn) if b"writing" in d]
    assert not last or min(last) > max(first)


def test_several_inputs_say_which_is_checked(scribble, tmp_path):
    other = tmp_path / "other.csv"
    other.write_bytes(scribble.read_bytes())
    code, seen = on_a_terminal(
        ["check", "--closed", str(scribble), str(other), "-o", str(tmp_path / "r.txt")],
        tmp_path / "out.txt",
    )
    assert code == 0
    assert b"checking input 1 of 2, " in seen and b"checking input 2 of 2, " in seen
    assert b"inputs, checking" not in seen  # the inputs read are not counted again


def test_quiet_and_pipes_show_nothing(scribble, tmp_path):
    code, seen = on_a_terminal(["check", "-q", "--closed", str(scribble)], tmp_path / "r.txt")
    assert code == 0 and seen == b""
    env = {**os.environ, "CARDINAL_PROGRESS_DELAY": "0"}
    run = subprocess.run(
        [CARDINAL, "check", "--closed", str(scribble)], capture_output=True, env=env
    )
    assert run.returncode == 0 and run.stderr == b""


def test_a_warning_takes_its_own_line(tmp_path):
    src = tmp_path / "rep.csv"
    rows = np.repeat(np.c_[np.arange(30_000.0), np.sin(np.arange(30_000.0))], 2, axis=0)
    np.savetxt(src, rows, delimiter=",", header="x,y", comments="", fmt="%.3f")
    code, seen = on_a_terminal(["check", str(src)], tmp_path / "r.txt")
    assert code == 0
    text = seen.decode()
    warning = "cardinal: warning: " + str(src)
    assert warning in text
    # the line was wiped before the warning was written: the warning starts a line
    before = text[: text.index(warning)]
    assert before == "" or before.endswith("\r\x1b[K")


def test_the_line_fits_a_narrow_terminal_when_stdout_is_a_file(scribble, tmp_path):
    code, seen = on_a_terminal(
        ["check", "--simplify", "1", "--closed", str(scribble)], tmp_path / "r.txt", 40
    )
    assert code == 0
    drawn = [part.split(b"\x1b[K")[0] for part in seen.split(b"\r") if part]
    assert drawn and max(len(d) for d in drawn) <= 39  # never wraps, so \r redraws it in place


def test_the_line_is_wiped_before_the_output_goes_down_a_pipe(scribble):
    """``cardinal check x | head`` on a terminal: the pipe's reader prints on the terminal
    too, so the line goes before the first byte of the output and is not drawn again.
    The pipe is not read until the terminal falls silent: the output, larger than a pipe
    holds, waits for it, and a line still up would be redrawn (``writing (3 s)``)."""
    master, slave = pty.openpty()
    env = {**os.environ, "CARDINAL_PROGRESS_DELAY": "0"}
    proc = subprocess.Popen([CARDINAL, "check", "--format", "json", "--closed", str(scribble)],
                            stdin=subprocess.DEVNULL, stdout=subprocess.PIPE, stderr=slave,
                            env=env)  # fmt: skip
    os.close(slave)
    assert proc.stdout is not None
    seen, deadline = b"", time.monotonic() + 30
    while time.monotonic() < deadline:
        ready, _, _ = select.select([master], [], [], 1.5)
        if not ready:
            break  # silent for three redraws
        try:
            seen += os.read(master, 65536)
        except OSError:
            break
    output = proc.stdout.read()
    os.close(master)
    assert proc.wait(timeout=60) == 0 and len(output) > 1 << 16
    assert b"cardinal: checking" in seen  # the line was drawn while checking
    assert seen.endswith(b"\r\x1b[K") and b"writing" not in seen  # and wiped, not redrawn


def test_no_line_is_drawn_over_points_typed_at_the_terminal():
    master, slave = pty.openpty()
    env = {**os.environ, "CARDINAL_PROGRESS_DELAY": "0"}
    proc = subprocess.Popen([CARDINAL, "path"], stdin=slave, stdout=subprocess.DEVNULL,
                            stderr=slave, env=env)  # fmt: skip
    os.close(slave)

    def read_for(seconds: float) -> bytes:
        seen = b""
        while True:
            ready, _, _ = select.select([master], [], [], seconds)
            if not ready:
                return seen
            try:
                chunk = os.read(master, 4096)
            except OSError:
                return seen
            if not chunk:
                return seen
            seen += chunk

    typed = read_for(0.5)
    os.write(master, b"0,0\n1,")  # half a line typed, then a pause of several redraws
    typed += read_for(1.5)
    os.write(master, b"1\n2,0\n\x04")
    read_for(3)
    os.close(master)
    assert proc.wait(timeout=60) == 0
    hint = b"reading points from stdin; Ctrl-D to end"
    assert hint in typed
    # no "cardinal: <stdin>: reading (1 s)" drawn over the typing (at no delay the line may
    # be drawn once before the reading starts, and wiped for the hint)
    assert b" s)" not in typed.split(hint)[1]
