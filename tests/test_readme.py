"""The README's examples run as written: a broken example fails ``make test``.

Every fenced ``sh`` block runs in ``bash -euo pipefail`` from a fresh empty
folder that holds ``samples/`` (a link to the repository's) and the small
inputs of ``make figures`` in ``build/figures/inputs/``, with the installed
``cardinal`` first on ``PATH``: what a reader who followed the set-up has.
Every ``python`` block runs with this interpreter from such a folder.  The
``make`` block runs as a user's Makefile on a folder of CSVs, twice, to show
that it is incremental.  ``console`` blocks are set-up transcripts (``make``,
``pip``); the make targets they name must exist.  Blocks that call jq or
ogr2ogr need them installed (``make test`` installs them from Debian).
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
import time
from pathlib import Path

import pytest
from conftest import REPO, SAMPLES

README = (REPO / "README.md").read_text(encoding="utf-8")
BIN = Path(sys.executable).parent
FENCE = re.compile(r"^```(\w*)\n(.*?)^```$", re.MULTILINE | re.DOTALL)
BLOCKS = [(m[1], m[2], README[: m.start()].count("\n") + 1) for m in FENCE.finditer(README)]
TOOLS = ("jq", "ogr2ogr")


def blocks(kind: str) -> list[tuple[str, int]]:
    return [(text, line) for k, text, line in BLOCKS if k == kind]


def cases(kind: str) -> list[object]:
    """Parameters named by the README line where each block starts."""
    return [pytest.param(text, line, id=f"line-{line}") for text, line in blocks(kind)]


def folder(tmp_path: Path) -> Path:
    """An empty working folder with the samples and the figures' small inputs."""
    from figures import INPUTS

    (tmp_path / "samples").symlink_to(SAMPLES)
    inputs = tmp_path / "build" / "figures" / "inputs"
    inputs.mkdir(parents=True)
    for name, text in INPUTS.items():
        (inputs / name).write_text(text, encoding="utf-8")
    return tmp_path


def environment() -> dict[str, str]:
    return {**os.environ, "PATH": f"{BIN}{os.pathsep}{os.environ.get('PATH', '')}"}


def test_the_readme_has_examples_of_every_kind():
    kinds = [k for k, _, _ in BLOCKS]
    assert kinds.count("sh") >= 10 and "python" in kinds and "make" in kinds
    assert all(k in ("sh", "python", "make", "console", "") for k in kinds), set(kinds)


@pytest.mark.parametrize(("text", "line"), cases("sh"))
def test_shell_examples_run(tmp_path, text, line):
    missing = [t for t in TOOLS if re.search(rf"\b{t}\b", text) and not shutil.which(t)]
    if missing:
        pytest.skip(f"README line {line} needs {', '.join(missing)} (make tools installs it)")
    done = subprocess.run(
        ["bash", "-euo", "pipefail", "-c", text],
        cwd=folder(tmp_path),
        env=environment(),
        capture_output=True,
        timeout=300,
    )
    assert done.returncode == 0, f"README line {line}:\n{text}\n{done.stderr.decode()}"
    assert b"Traceback" not in done.stderr


def test_the_top_picture_is_what_its_command_draws(tmp_path):
    """The figure under "What it draws" is the output of the command printed under it."""
    (text,) = [t for t, _ in blocks("sh") if "-o natural-vs-catmull-rom.svg" in t]
    subprocess.run(["bash", "-c", text], cwd=folder(tmp_path), env=environment(), check=True)
    made = (tmp_path / "natural-vs-catmull-rom.svg").read_bytes()
    assert made == (SAMPLES / "figures" / "natural-vs-catmull-rom.svg").read_bytes()
    assert "](samples/figures/natural-vs-catmull-rom.svg)" in README.split("## Recipes")[0]


@pytest.mark.parametrize(("text", "line"), cases("python"))
def test_python_examples_run(tmp_path, text, line):
    done = subprocess.run(
        [sys.executable, "-c", text], cwd=folder(tmp_path), capture_output=True, timeout=300
    )
    assert done.returncode == 0, f"README line {line}:\n{done.stderr.decode()}"


def test_the_makefile_recipe_is_incremental_and_one_process(tmp_path):
    ((text, line),) = blocks("make")
    (tmp_path / "Makefile").write_text(text, encoding="utf-8")
    data = tmp_path / "data"
    data.mkdir()
    for name in ("hexagon.csv", "wave.txt", "zigzag.csv"):
        (data / (Path(name).stem + ".csv")).write_bytes((SAMPLES / name).read_bytes())

    def make() -> str:
        done = subprocess.run(["make"], cwd=tmp_path, env=environment(), capture_output=True)
        assert done.returncode == 0, f"README line {line}: {done.stderr.decode()}"
        return done.stdout.decode()

    first = make()
    assert first.count("cardinal svg") == 1  # one process for every file
    assert sorted(p.name for p in (tmp_path / "figures").glob("*.svg")) == [
        "hexagon.svg",
        "wave.svg",
        "zigzag.svg",
    ]
    assert "cardinal" not in make()  # nothing changed: nothing to do
    later = time.time() + 5
    os.utime(data / "wave.csv", (later, later))
    again = make()
    assert "cardinal svg data/wave.csv --out-dir figures" in again
    assert "hexagon" not in again and "zigzag" not in again


def test_console_transcripts_name_real_make_targets():
    targets = set()
    for text, _ in blocks("console"):
        targets |= set(re.findall(r"^\$ make ([a-z-]+)", text, re.MULTILINE))
    targets |= set(re.findall(r"`make ([a-z-]+)", README))
    assert {"demo", "setup", "test", "test-oldest"} <= targets
    for target in sorted(targets):
        done = subprocess.run(["make", "-n", target], cwd=REPO, capture_output=True)
        assert done.returncode == 0, (target, done.stderr.decode())


def slug(heading: str) -> str:
    """GitHub's anchor of a heading: lowercased, punctuation dropped, spaces to hyphens."""
    text = re.sub(r"[^\w\- ]", "", heading.strip().lower())
    return text.replace(" ", "-")


def test_links_inside_the_readme_resolve():
    outside = FENCE.sub("", README)
    anchors = {slug(h) for h in re.findall(r"^#+ (.+)$", outside, re.MULTILINE)}
    links = re.findall(r"\]\(#([^)]+)\)", outside)
    assert links and set(links) <= anchors, sorted(set(links) - anchors)
    for path in re.findall(r"\]\(((?:samples|tests|cli|spline)/[^)#]+)\)", outside):
        assert (REPO / path).exists(), path
