"""Hostile input, round two: races, hangs, unbounded reads, failures one by one, signals.

Each test reproduces a break of the README's contract as an attacker or an
unlucky user would meet it: a real concurrent symlink, a ten-byte option,
devices and pipes that never end, a batch where one input fails in each way,
a signal in the middle of a write.  Hangs are bounded by the subprocess
timeout (a limit, not a timing assertion); memory by ``RLIMIT_AS`` on the
child process.
"""

from __future__ import annotations

import os
import platform
import resource
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from conftest import SAMPLES, files_in, invoke

CARDINAL = Path(sys.executable).parent / "cardinal"
TRIANGLE = b"x,y\n0,0\n4,0\n1,3\n"
READ = {"x86_64": "0 ", "aarch64": "63 "}.get(platform.machine())  # the read syscall's number

pytestmark = pytest.mark.skipif(not CARDINAL.exists(), reason="the cardinal script is not here")


def blocked_on_stdin(proc: subprocess.Popen[bytes], limit: float = 30.0) -> None:
    """Wait until ``proc`` sits in ``read(0, ...)``: it has done everything it does before."""
    end = time.monotonic() + limit
    while time.monotonic() < end and proc.poll() is None:
        try:
            call = Path(f"/proc/{proc.pid}/syscall").read_text()
        except OSError:
            call = ""
        if READ is not None and call.startswith(READ + "0x0 "):
            return
        if READ is None:  # another machine: give it time instead
            time.sleep(2.0)
            return
        time.sleep(0.01)
    raise AssertionError("the command never waited on stdin")


def limited(megabytes: int) -> object:
    """A ``preexec_fn`` capping the child's address space."""

    def cap() -> None:
        size = megabytes << 20
        resource.setrlimit(resource.RLIMIT_AS, (size, size))

    return cap


# ----------------------------------------------------------------------------- out-dir race


def test_a_symlink_made_during_the_run_cannot_send_out_dir_output_elsewhere(tmp_path):
    """The link appears after every check made before reading; the write replaces it."""
    outside = tmp_path / "outside.txt"
    outside.write_bytes(b"precious\n")
    (tmp_path / "race").mkdir()
    proc = subprocess.Popen(
        [str(CARDINAL), "svg", "-", "--out-dir", "race"],
        cwd=tmp_path,
        stdin=subprocess.PIPE,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
    )
    blocked_on_stdin(proc)
    (tmp_path / "race" / "stdin.svg").symlink_to("../outside.txt")
    out, err = proc.communicate(TRIANGLE, timeout=60)
    assert (proc.returncode, out, err) == (0, b"", b"")
    assert outside.read_bytes() == b"precious\n"
    written = tmp_path / "race" / "stdin.svg"
    assert not written.is_symlink() and written.read_bytes().startswith(b"<?xml")
    assert files_in(tmp_path / "race") == ["stdin.svg"]


def test_a_folder_swapped_for_a_link_during_the_run_is_not_followed(tmp_path):
    """``--out-dir`` is made and opened before any input is read: a swap later changes nothing."""
    (tmp_path / "elsewhere").mkdir()
    proc = subprocess.Popen(
        [str(CARDINAL), "svg", "-", "--out-dir", "shared/out"],
        cwd=tmp_path,
        stdin=subprocess.PIPE,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
    )
    blocked_on_stdin(proc)
    assert (tmp_path / "shared" / "out").is_dir()  # made at the start
    os.rename(tmp_path / "shared" / "out", tmp_path / "shared" / "was")
    os.symlink("../elsewhere", tmp_path / "shared" / "out")
    out, err = proc.communicate(TRIANGLE, timeout=60)
    assert (proc.returncode, err) == (0, b"")
    assert files_in(tmp_path / "elsewhere") == []
    assert files_in(tmp_path / "shared" / "was") == ["stdin.svg"]


def test_the_folder_of_o_swapped_during_the_run_is_not_followed(tmp_path):
    (tmp_path / "d").mkdir()
    (tmp_path / "elsewhere").mkdir()
    proc = subprocess.Popen(
        [str(CARDINAL), "path", "-", "-o", "d/out.txt"],
        cwd=tmp_path,
        stdin=subprocess.PIPE,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
    )
    blocked_on_stdin(proc)
    os.rename(tmp_path / "d", tmp_path / "d.old")
    os.symlink("elsewhere", tmp_path / "d")
    _, err = proc.communicate(TRIANGLE, timeout=60)
    assert (proc.returncode, err) == (0, b"")
    assert files_in(tmp_path / "elsewhere") == [] and files_in(tmp_path / "d.old") == ["out.txt"]


def test_a_made_folder_left_empty_is_removed(tmp_path):
    done = subprocess.run(
        [str(CARDINAL), "svg", "missing.csv", "--out-dir", "new/out"],
        cwd=tmp_path,
        capture_output=True,
    )
    assert done.returncode == 2 and files_in(tmp_path) == ["new"]  # the parent stays: mkdir -p
    assert files_in(tmp_path / "new") == []


@pytest.mark.parametrize("kind", ["null", "fifo", "folder"])
def test_o_naming_a_link_follows_it_at_the_start(tmp_path, kind):
    """A link to /dev/null, a FIFO or a folder: written through, or refused, never replaced."""
    import threading

    got: list[bytes] = []
    if kind == "null":
        os.symlink("/dev/null", tmp_path / "out")
    elif kind == "fifo":
        os.mkfifo(tmp_path / "ff")
        os.symlink("ff", tmp_path / "out")
        reader = threading.Thread(target=lambda: got.append((tmp_path / "ff").read_bytes()))
        reader.start()
    else:
        (tmp_path / "dd").mkdir()
        os.symlink("dd", tmp_path / "out")
    done = subprocess.run(
        [str(CARDINAL), "path", str(SAMPLES / "hexagon.csv"), "-o", "out"],
        cwd=tmp_path,
        capture_output=True,
        timeout=60,
    )
    assert (tmp_path / "out").is_symlink()
    if kind == "folder":
        assert (done.returncode, done.stderr) == (
            2,
            b"cardinal: out: cannot write: Is a directory\n",
        )
    else:
        assert (done.returncode, done.stderr) == (0, b"")
    if kind == "fifo":
        reader.join(timeout=60)
        assert got and got[0].startswith(b"M0,0")


def test_a_fifo_at_the_target_swapped_for_a_link_is_not_followed(tmp_path):
    """The FIFO seen at the start must still be one at write time (O_NOFOLLOW)."""
    os.mkfifo(tmp_path / "t")
    (tmp_path / "victim.txt").write_bytes(b"precious\n")
    proc = subprocess.Popen(
        [str(CARDINAL), "path", "-", "-o", "t"],
        cwd=tmp_path,
        stdin=subprocess.PIPE,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
    )
    blocked_on_stdin(proc)
    os.symlink("victim.txt", tmp_path / "link")
    os.replace(tmp_path / "link", tmp_path / "t")
    _, err = proc.communicate(TRIANGLE, timeout=60)
    assert proc.returncode == 2
    assert err.decode().startswith("cardinal: t: cannot write: ")
    assert (tmp_path / "victim.txt").read_bytes() == b"precious\n"


def test_a_symlink_at_the_target_of_o_made_during_the_run_is_replaced(tmp_path):
    outside = tmp_path / "outside.txt"
    outside.write_bytes(b"precious\n")
    proc = subprocess.Popen(
        [str(CARDINAL), "path", "-", "-o", "out.txt"],
        cwd=tmp_path,
        stdin=subprocess.PIPE,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
    )
    blocked_on_stdin(proc)
    (tmp_path / "out.txt").symlink_to("outside.txt")
    _, err = proc.communicate(TRIANGLE, timeout=60)
    assert proc.returncode == 0, err
    assert outside.read_bytes() == b"precious\n"
    assert not (tmp_path / "out.txt").is_symlink()
    assert (tmp_path / "out.txt").read_bytes().startswith(b"M0,0")


# ----------------------------------------------------------------------------- hangs


@pytest.mark.parametrize("option", ["--width", "--height"])
@pytest.mark.parametrize("value", ["1e-1000000", "1e+999999999", "9" * 100_000, "0." + "0" * 5000])
def test_a_huge_length_value_is_refused_at_once(tmp_path, option, value):
    done = subprocess.run(
        [str(CARDINAL), "svg", str(SAMPLES / "hexagon.csv"), "-o", "w.svg", option, value],
        cwd=tmp_path,
        capture_output=True,
        timeout=30,  # the hang: minutes before the fix
    )
    assert done.returncode == 2 and files_in(tmp_path) == []
    (line,) = done.stderr.decode().splitlines()
    assert line.startswith(f"cardinal: {option}: invalid length ") and len(line) < 200


# ----------------------------------------------------------------------------- one by one


def test_out_dir_tries_every_input_and_reports_every_failure(tmp_path, monkeypatch):
    """A bad input, a drawing too small to write, a folder at a target, a full disk."""
    from cli import output

    for name, data in [
        ("a.csv", TRIANGLE),
        ("bad.csv", b"x,y\n0,0\n1,oops\n"),
        ("tiny.csv", b"x,y\n0,0\n1e-300,0\n0,1e-300\n"),
        ("d.csv", TRIANGLE),
        ("e.csv", TRIANGLE),
        ("full.csv", TRIANGLE),
        ("g.csv", TRIANGLE),
    ]:
        (tmp_path / name).write_bytes(data)
    (tmp_path / "out").mkdir()
    (tmp_path / "out" / "e.svg").mkdir()  # a folder where e.svg goes
    real = os.replace

    def full_for_one(src: object, dst: object, **kwargs: object) -> None:
        if dst == "full.svg":
            raise OSError(28, "No space left on device")
        real(src, dst, **kwargs)  # type: ignore[arg-type]

    monkeypatch.setattr(output.os, "replace", full_for_one)
    monkeypatch.chdir(tmp_path)
    names = ["a.csv", "bad.csv", "tiny.csv", "d.csv", "e.csv", "full.csv", "g.csv"]
    run = invoke(["svg", *names, "--out-dir", "out"])
    assert run.code == 2 and run.out == b""
    assert run.err == [
        "cardinal: bad.csv:3:2: not a number in column 'y': 'oops'",
        "cardinal: tiny.csv: the drawing's extent 1e-300 is too small for fixed-point output "
        "with at most 17 decimals; scale the input",
        "cardinal: out/e.svg: cannot write: Is a directory",
        "cardinal: out/full.svg: cannot write: No space left on device",
    ]
    assert files_in(tmp_path / "out") == ["a.svg", "d.svg", "e.svg", "g.svg"]
    assert (tmp_path / "out" / "g.svg").read_bytes().startswith(b"<?xml")


def test_a_fill_on_a_split_curve_fails_that_input_only(tmp_path, monkeypatch):
    """A path over 8 MB is split; a fill cannot be split with it: that input fails alone (a
    closed curve: an open one has no inside, and a fill leaves it unfilled)."""
    import numpy as np

    a = np.arange(400_000) * (2 * np.pi / 400_000)
    xy = np.column_stack([1e6 * np.cos(a) + 0.123456, 1e6 * np.sin(a) + 0.654321])
    (tmp_path / "long.csv").write_bytes(
        b"x,y\n" + "".join(f"{x:.6f},{y:.6f}\n" for x, y in xy).encode()
    )
    (tmp_path / "short.csv").write_bytes(TRIANGLE)
    monkeypatch.chdir(tmp_path)
    run = invoke(
        [
            "svg",
            "long.csv",
            "short.csv",
            "--fill",
            "red",
            "--precision",
            "6",
            "--out-dir",
            "out",
            "--closed",
        ]  # fmt: skip
    )
    assert run.code == 2
    assert len(run.err) == 1 and run.err[0].startswith("cardinal: long.csv: a fill needs"), run.err
    assert files_in(tmp_path / "out") == ["short.svg"]


# ----------------------------------------------------------------------------- bounded reads

HARNESS = """
import resource, sys
cap = int(sys.argv[1]) << 20
resource.setrlimit(resource.RLIMIT_AS, (cap, cap))
import cli.read.model
cli.read.model.MAX_INPUT_BYTES = int(sys.argv[2])
from cli.main import main
sys.argv = ["cardinal", *sys.argv[3:]]
main()
"""


def capped(args: list[str], cwd: Path, megabytes: int, limit: int, stdin: object = None):
    """``cardinal ARGS`` in a child capped at ``megabytes`` of memory, input limit ``limit``."""
    return subprocess.run(
        [sys.executable, "-c", HARNESS, str(megabytes), str(limit), *args],
        cwd=cwd,
        stdin=stdin,
        capture_output=True,
        timeout=120,
    )


@pytest.mark.parametrize("device", ["/dev/zero", "/dev/urandom"])
def test_an_endless_device_is_refused_at_the_limit(tmp_path, device):
    limit = 50 << 20
    done = capped(["path", device], tmp_path, 600, limit)
    assert done.returncode == 2
    assert done.stderr.decode() == (
        f"cardinal: {device}: over {limit + (64 << 20)} bytes, more than the limit of {limit} "
        "(1 GiB)\n"
    )


def test_an_endless_stdin_is_refused_at_the_limit(tmp_path):
    limit = 50 << 20
    with open("/dev/zero", "rb") as zero:
        done = capped(["path"], tmp_path, 600, limit, stdin=zero)
    assert done.returncode == 2 and b"more than the limit of 52428800" in done.stderr
    # a pipe a little over the limit: its size is said exactly
    feed = subprocess.Popen(["head", "-c", str(limit + 1000), "/dev/zero"], stdout=subprocess.PIPE)
    done = capped(["path"], tmp_path, 600, limit, stdin=feed.stdout)
    feed.wait()
    assert done.stderr.decode() == (
        f"cardinal: <stdin>: {limit + 1000} bytes, more than the limit of {limit} (1 GiB)\n"
    )


def test_a_huge_field_is_quoted_short_and_read_in_a_few_times_its_size(tmp_path):
    """100 MB of digits in one field: a one-line message, memory within a few times the input."""
    (tmp_path / "huge.csv").write_bytes(b"0,0\n1," + b"7" * 100_000_000 + b"\n2,0\n")
    done = capped(["path", "huge.csv"], tmp_path, 850, 1 << 30)
    assert done.returncode == 2
    (line,) = done.stderr.decode().splitlines()
    assert line == ("cardinal: huge.csv:2:2: number out of range in column 2: " + "7" * 40 + "...")
    (tmp_path / "word.csv").write_bytes(b"x,y\n0,0\n1," + b"7" * 100_000_000 + b"z\n")
    done = capped(["path", "word.csv"], tmp_path, 850, 1 << 30)
    assert done.stderr.decode() == (
        f"cardinal: word.csv:3:2: not a number in column 'y': '{'7' * 40}'...\n"
    )


@pytest.mark.parametrize(
    "script",
    [
        "{c} path <(printf '0,0\\n1,1\\n')",  # process substitution
        "printf '0,0\\n1,1\\n' | {c} path /dev/stdin",  # /dev/stdin on a pipe
        "mkfifo f; (printf '0,0\\n1,1\\n' > f &); {c} path f",  # a FIFO
    ],
)
def test_pipes_under_any_name_are_read_like_stdin(tmp_path, script):
    done = subprocess.run(
        ["bash", "-c", script.format(c=CARDINAL)], cwd=tmp_path, capture_output=True, timeout=60
    )
    assert (done.returncode, done.stdout, done.stderr) == (
        0,
        b"M0,0C0.3333,-0.3333 0.6667,-0.6667 1,-1\n",
        b"",
    )


def test_a_proc_file_is_read_and_judged_as_text(tmp_path):
    done = subprocess.run([str(CARDINAL), "path", "/proc/self/status"], capture_output=True)
    assert done.returncode == 2
    assert done.stderr.decode().startswith("cardinal: /proc/self/status:")
    assert "Invalid argument" not in done.stderr.decode()


# ----------------------------------------------------------------------------- signals


def wavy(n: int) -> bytes:
    import numpy as np

    a = np.arange(n) * (2.0 * np.pi / n)
    x = np.rint(1e6 * np.cos(a)).astype(np.int64)
    y = np.rint(8e5 * np.sin(a) + 1e5 * np.sin(5 * a)).astype(np.int64)
    return ("%d,%d\n" * n % tuple(np.column_stack([x, y]).ravel().tolist())).encode()


@pytest.mark.parametrize(
    ("signum", "code"), [(signal.SIGTERM, 143), (signal.SIGHUP, 129), (signal.SIGINT, 130)]
)
def test_a_signal_during_a_write_leaves_the_old_file_and_no_partial(tmp_path, signum, code):
    """The text of 4 million points streams for a while: the signal lands inside the write.

    On a loaded machine the poller may see the partial file late, or not at all
    (then the run is tried again); a signal after the rename finds the new file
    whole.  Either way no partial file stays and the file is never a part.
    """
    (tmp_path / "big.csv").write_bytes(wavy(250_000))
    args = [str(CARDINAL), "sample", "--closed", "--per-segment", "16", "big.csv", "-o", "out.csv"]
    for _ in range(3):
        (tmp_path / "out.csv").write_bytes(b"old\n")
        proc = subprocess.Popen(args, cwd=tmp_path, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
        partial = None
        while partial is None and proc.poll() is None:
            partial = next(
                (n for n in os.listdir(tmp_path) if n.endswith(".cardinal-partial")), None
            )
            time.sleep(0.001)
        if partial is not None and proc.poll() is None:
            proc.send_signal(signum)
        out, err = proc.communicate(timeout=120)
        assert sorted(os.listdir(tmp_path)) == ["big.csv", "out.csv"]  # no partial file left
        written = (tmp_path / "out.csv").read_bytes()
        if proc.returncode == 0:  # finished before the signal could be sent: again
            continue
        assert (proc.returncode, out, err) == (code, b"", b"")
        assert written == b"old\n" or written.startswith(b"x,y\n") and len(written) > 10**7
        break
    else:
        raise AssertionError("the signal never met a running write")


def test_a_signal_before_any_output_writes_nothing(tmp_path):
    proc = subprocess.Popen(
        [str(CARDINAL), "path", "-", "-o", "out.txt"],
        cwd=tmp_path,
        stdin=subprocess.PIPE,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
    )
    blocked_on_stdin(proc)
    proc.send_signal(signal.SIGTERM)
    out, err = proc.communicate(timeout=60)
    assert (proc.returncode, out, err) == (143, b"", b"")
    assert files_in(tmp_path) == []


# ------------------------------------------------------------------------- ordinary I/O failures


@pytest.mark.parametrize("command", ["path", "svg", "sample", "check"])
def test_a_full_disk_behind_stdout_is_one_line(tmp_path, command):
    with open("/dev/full", "wb") as full:
        done = subprocess.run(
            [str(CARDINAL), command, str(SAMPLES / "hexagon.csv")],
            stdout=full,
            stderr=subprocess.PIPE,
        )
    assert (done.returncode, done.stderr) == (
        2,
        b"cardinal: <stdout>: cannot write: No space left on device\n",
    )


def test_a_long_legal_output_name_is_written_and_a_too_long_one_is_one_line(tmp_path):
    legal, too_long = "b" * 240 + ".txt", "a" * 256
    ok = subprocess.run(
        [str(CARDINAL), "path", str(SAMPLES / "hexagon.csv"), "-o", legal], cwd=tmp_path
    )
    assert ok.returncode == 0 and files_in(tmp_path) == [legal]
    bad = subprocess.run(
        [str(CARDINAL), "path", str(SAMPLES / "hexagon.csv"), "-o", too_long],
        cwd=tmp_path,
        capture_output=True,
    )
    assert bad.returncode == 2
    assert bad.stderr == f"cardinal: {too_long}: cannot write: File name too long\n".encode()
    assert files_in(tmp_path) == [legal]


# ----------------------------------------------------------------------------- names


HOSTILE_NAMES = ["evil\x1b[2J\u202etxt", "zero\u200dwidth\ufeff", "iso\u2066late\u2069"]


@pytest.mark.parametrize("stem", HOSTILE_NAMES)
def test_names_from_file_stems_are_cleaned_and_sources_escaped(tmp_path, stem):
    (tmp_path / f"{stem}.csv").write_bytes(TRIANGLE)
    text = invoke(["check", str(tmp_path / f"{stem}.csv")]).text
    first = text.splitlines()[0]
    assert not any(c in first for c in "\x1b\u202e\u200d\ufeff\u2066\u2069"), repr(first)
    assert first.startswith(
        stem.translate({ord(c): "\ufffd" for c in "\x1b\u202e\u200d\ufeff\u2066\u2069"})
    )
    path = invoke(["path", "--tension", "-1", str(tmp_path / f"{stem}.csv")])
    bad = invoke(["path", str(tmp_path / f"{stem}.csv")], None)
    assert bad.code == 0 and path.code == 2
    assert "\x1b" not in "".join(path.err)


def test_a_file_name_that_is_not_utf8_is_reported_by_every_command(tmp_path):
    name = os.fsdecode(b"bad\xff.csv")
    (tmp_path / name).write_bytes(TRIANGLE)
    done = subprocess.run(
        [str(CARDINAL), "check", name], cwd=tmp_path, capture_output=True, timeout=60
    )
    assert done.returncode == 0, done.stderr
    assert done.stdout.startswith("bad\ufffd (bad\\udcff.csv): open, 3 points".encode())
    (tmp_path / os.fsdecode(b"worse\xff.csv")).write_bytes(b"x,y\n0,0\n1,oops\n")
    done = subprocess.run(
        [str(CARDINAL), "check", os.fsdecode(b"worse\xff.csv")], cwd=tmp_path, capture_output=True
    )
    assert done.stderr == b"cardinal: worse\\udcff.csv:3:2: not a number in column 'y': 'oops'\n"


@pytest.mark.parametrize(
    "name", ["#x", "a #b", "  padded  ", "=SUM(A1)", "+1", "-x", "@here", 'q"t']
)
def test_sample_csv_reads_back_every_curve_whatever_its_name(name):
    doc = [
        {"name": name, "points": [[0, 0], [1, 2], [3, 1]]},
        {"name": "plain", "points": [[5, 5], [6, 5]]},
    ]
    import json

    out = invoke(["sample", "--per-segment", "1"], json.dumps(doc)).out
    assert out.decode().splitlines()[1].startswith('"')  # quoted
    back = invoke(["check", "--format", "json"], out)
    assert back.code == 0, back.err
    names = [c["name"] for c in json.loads(back.out)["curves"]]
    assert names == [name, "plain"]


@pytest.mark.parametrize(
    ("text", "place"),
    [
        (b'0,"0\n1,1\n2,0\n', "1:3"),
        (b'x,y\n0,0\n1,"1\n', "3:3"),
        (b'x,y\n0,0\n1,1"x\n', "3:4"),
        (b'0 "0\n1 1\n', "1:3"),
    ],
)
def test_an_unterminated_or_misplaced_quote_is_an_input_error(text, place):
    run = invoke(["path"], text)
    assert (run.code, run.out) == (2, b"")
    assert run.err == [
        f"cardinal: <stdin>:{place}: unterminated or misplaced quote "
        '(quote a whole field, and double a " inside it)'
    ]


# ----------------------------------------------------------------------------- memory of samplings


@pytest.mark.parametrize("options", [["--spacing", "5e-6"], ["--tolerance", "1e-11"]])
def test_the_non_uniform_samplings_fit_in_a_few_times_their_output(tmp_path, options):
    """4 million points (64 MB of coordinates): once over a GB, now a few hundred MB."""
    done = capped(["sample", str(SAMPLES / "hexagon.csv"), *options, "-o", "out.csv"],
                  tmp_path, 700, 1 << 30)  # fmt: skip
    assert (done.returncode, done.stderr) == (0, b"")
    with open(tmp_path / "out.csv", "rb") as out:
        rows = sum(1 for _ in out)
    assert rows > 1_000_000


# ----------------------------------------------------------------------------- the user's terms


def test_a_tension_too_large_is_said_in_the_users_terms(tmp_path):
    (tmp_path / "tri.csv").write_bytes(TRIANGLE)
    for command in ("check", "path", "svg", "sample"):
        run = invoke([command, str(tmp_path / "tri.csv"), "--tension", "1e308"])
        assert (run.code, run.out) == (2, b"")
        assert run.err == [
            f"cardinal: {tmp_path / 'tri.csv'}:2: curve 'tri': its control points reach beyond "
            "±1e300 (a tension too large for these coordinates?)"
        ]


@pytest.mark.parametrize(
    ("data", "line"),
    [
        (b"0,0\n1e300,1e300\n2e300,0\n", "<stdin>:2:1: beyond +-1e+75 in column 1: 1e300"),
        (b"x,y\n0,0\n1,1\n4,1e76\n", "<stdin>:4:2: beyond +-1e+75 in column 'y': 1e76"),
        (b"[[0,0],[1,1e76]]", "<stdin>: $[1][1]: beyond +-1e+75: 1e+76"),
        (b'{"type": "LineString", "coordinates": [[0, 0], [1, 2], [-1e76, 0]]}',
         "<stdin>: $.coordinates[2][0]: beyond +-1e+75: -1e+76"),
    ],
)  # fmt: skip
def test_coordinates_out_of_range_are_said_at_their_place(data, line):
    """What the library refuses is refused at the door, where the line and column are known
    (it said the curve's first line and the point's index), in the user's words."""
    run = invoke(["path"], data)
    assert run.code == 2
    assert run.err == [f"cardinal: {line}"]
    assert "`" not in run.err[0] and "np." not in run.err[0]


@pytest.mark.parametrize("scale", [1e-323, 1e-170, 1e-160, 1e-100, 1.0, 1e60, 1e75])
def test_the_report_decides_the_same_at_every_scale(scale):
    """A closed triangle: convex, simple, clockwise, containing its polygon, at any size."""
    import json

    text = f"0,0\n{0.3 * scale!r},{0.8 * scale!r}\n{scale!r},0\n"
    run = invoke(["check", "--closed", "--format", "json"], text)
    assert (run.code, run.err) == (0, [])
    (r,) = json.loads(run.out)["curves"]
    assert (r["convex"], r["simple"], r["orientation"], r["contains_polygon"]) == (
        True,
        True,
        "clockwise",
        True,
    )
    assert r["length"] > 0
    assert r["tolerance"] > 0 or scale < 1e-300  # a millionth of a subnormal size is 0
    assert r["bbox"][2] == pytest.approx(scale * 1.0, rel=0.2)


# ----------------------------------------------------------------------- full and closed streams


@pytest.mark.parametrize("args", [["--help"], ["svg", "--help"], ["--version"]], ids=" ".join)
def test_help_and_version_to_a_full_disk_are_one_line(args):
    with open("/dev/full", "wb") as full:
        done = subprocess.run([str(CARDINAL), *args], stdout=full, stderr=subprocess.PIPE)
    assert (done.returncode, done.stderr) == (
        2,
        b"cardinal: <stdout>: cannot write: No space left on device\n",
    )


def test_a_full_stderr_keeps_the_exit_code_of_the_error(tmp_path):
    with open("/dev/full", "wb") as full:
        usage = subprocess.run([str(CARDINAL), "frob"], stderr=full)
        missing = subprocess.run([str(CARDINAL), "path", "missing.csv"], stderr=full, cwd=tmp_path)
    assert usage.returncode == 2 and missing.returncode == 2


def test_help_with_stdout_closed_is_one_line():
    done = subprocess.run(["bash", "-c", f"{CARDINAL} check --help >&-"], capture_output=True)
    assert (done.returncode, done.stderr) == (
        2,
        b"cardinal: stdout is closed; nothing to show the help or version on\n",
    )


# ----------------------------------------------------------------------------- short quotes


@pytest.mark.parametrize(
    "options",
    [
        ["--compare", "x" * 5000],
        ["--compare", "tension=" + "1," * 100_000 + "1"],
        ["--stroke-width", "x" * 5000],
        ["--stroke", "#" + "f" * 5000],
        ["--show", "points," + "y" * 5000],
        ["--tension", "z" * 5000],
        ["--width", "1" + "0" * 5000 + "e-4990"],
    ],
    ids=lambda o: o[0],
)
def test_a_long_option_value_is_quoted_short(options):
    run = invoke(["svg", str(SAMPLES / "hexagon.csv"), *options])
    assert run.code == 2
    (line,) = run.err
    assert len(line) < 300 and "Exceeds the limit" not in line, line[:300]


def test_a_missing_option_value_points_to_its_commands_help():
    run = invoke(["svg", str(SAMPLES / "hexagon.csv"), "--width"])
    assert run.err == ["cardinal: option '--width' requires an argument (see cardinal svg --help)"]


def test_stroke_width_is_bounded():
    for bad in ("1e308", "5e-324"):
        run = invoke(["svg", str(SAMPLES / "hexagon.csv"), "--stroke-width", bad])
        assert run.err == [
            f"cardinal: --stroke-width: stroke width must be from 1e-15 to 1e15, got {bad!r}"
        ]


def test_the_tolerance_in_a_message_is_the_one_given():
    run = invoke(["sample", str(SAMPLES / "hexagon.csv"), "--tolerance", "1e-300"])
    assert run.code == 2 and "--tolerance 1e-300 asks for" in run.err[0]


def test_line_separators_in_names_and_line_ends_in_file_names_are_visible(tmp_path):
    import json

    doc = [{"name": "a\u2028b\u2029c", "points": [[0, 0], [1, 1]]}]
    report = invoke(["check", "--format", "json"], json.dumps(doc)).out
    assert json.loads(report)["curves"][0]["name"] == "a\ufffdb\ufffdc"
    bad = tmp_path / "two\nlines.csv"
    bad.write_bytes(b"x,y\n0,0\n1,oops\n")
    run = invoke(["path", str(bad)])
    assert run.err == [
        f"cardinal: {tmp_path}/two\\nlines.csv:3:2: not a number in column 'y': 'oops'"
    ]
