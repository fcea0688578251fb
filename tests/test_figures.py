"""``tests/figures.py`` (``make figures``): every README figure is made, renders, is current.

The committed copies in ``samples/figures/`` must equal what the script draws
today from a fresh output folder; the figures' geometry is checked against
hand computations (the case i apex, the case ii chord crossing).
"""

from __future__ import annotations

import re
import shutil
import subprocess
import sys
from pathlib import Path
from xml.etree import ElementTree

import numpy as np
import pytest
from conftest import REPO, parse_path

COMMITTED = REPO / "samples" / "figures"
CARDINAL = Path(sys.executable).parent / "cardinal"
RSVG = shutil.which("rsvg-convert")
SVG = "{http://www.w3.org/2000/svg}"

pytestmark = pytest.mark.skipif(not CARDINAL.exists(), reason="the cardinal script is not here")


@pytest.fixture(scope="module")
def fresh(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("figures")
    done = subprocess.run(
        [sys.executable, str(REPO / "tests" / "figures.py"), str(out)],
        capture_output=True,
        text=True,
        cwd=REPO,
        check=False,
    )
    assert done.returncode == 0, done.stderr
    return out


def readme_figures() -> list[str]:
    text = (REPO / "README.md").read_text(encoding="utf-8")
    return re.findall(r"!\[[^\]]*\]\((samples/figures/[^)]+)\)", text)


def test_every_readme_figure_is_committed_and_generated(fresh):
    for ref in readme_figures():
        name = Path(ref).name
        assert (REPO / ref).is_file(), ref
        assert (fresh / name).is_file(), f"figures.py does not make {name}"


def test_committed_figures_equal_fresh_ones(fresh):
    generated = sorted(p.name for p in fresh.glob("*.svg"))
    committed = sorted(p.name for p in COMMITTED.glob("*.svg"))
    assert generated == committed and len(generated) == 12
    for name in generated:
        assert (COMMITTED / name).read_bytes() == (fresh / name).read_bytes(), (
            f"samples/figures/{name} is stale: make figures && cp build/figures/*.svg "
            "samples/figures/"
        )
        assert (COMMITTED / name).stat().st_size < 200_000


@pytest.mark.skipif(RSVG is None, reason="rsvg-convert is not installed")
def test_figures_render_with_ink(fresh):
    from test_render import decode_png

    for svg in sorted(fresh.glob("*.svg")):
        done = subprocess.run([RSVG, "--format", "png", str(svg)], capture_output=True, check=False)
        assert done.returncode == 0, done.stderr
        image = decode_png(done.stdout)
        dark = (image[..., :3].astype(int).sum(axis=2) < 300) & (image[..., 3] > 0)
        assert dark.sum() > 500, f"{svg.name} is nearly blank"


def layer_paths(svg: Path, j: int) -> list[str]:
    root = ElementTree.parse(svg).getroot()
    (group,) = [g for g in root.iter(f"{SVG}g") if g.get("class") == f"layer-{j}"]
    return [p.get("d", "") for p in group.iter(f"{SVG}path")]


def test_case_i_curves_follow_the_tangent_triangle(fresh):
    # T0 = (1, 2), T1 = (1, -1), chord (4, 0): x = 4/3, y = 8/3, apex (4/3, 8/3), by hand
    (triangle,) = layer_paths(fresh / "case-i.svg", 0)
    segments, _, _ = parse_path(triangle)
    np.testing.assert_allclose(segments[0, 3], [4 / 3, -8 / 3], atol=1e-3)
    for j, t in enumerate([1, 2, 3, 6], start=1):
        (d,) = layer_paths(fresh / "case-i.svg", j)
        (seg,), _, _ = parse_path(d)
        # the handles are t/3 of the triangle's sides (y drawn down)
        np.testing.assert_allclose(seg[1], [t / 3 * 4 / 3, -t / 3 * 8 / 3], atol=1e-3)
        np.testing.assert_allclose(seg[2], [4 - t / 3 * 8 / 3, -t / 3 * 8 / 3], atol=1e-3)
    # t = 6: the cusp, B'(1/2) = 3/4 (p1 + c2 - c1 - p0) = 0
    (d,) = layer_paths(fresh / "case-i.svg", 4)
    (seg,), _, _ = parse_path(d)
    np.testing.assert_allclose(seg[2] + seg[3] - seg[0] - seg[1], [0, 0], atol=2e-3)


def test_case_ii_marks_the_chord_crossing_at_half(fresh):
    # magnitudes from the mirrored solve x' = 3, y' = 1: c1 = (2, 2), c2 = (10/3, -2), by hand;
    # B(1/2) = (p0 + 3 c1 + 3 c2 + p1) / 8 = (5/2, 0): on the chord
    root = ElementTree.parse(fresh / "case-ii.svg").getroot()
    circles = [
        (float(c.get("cx", "nan")), float(c.get("cy", "nan"))) for c in root.iter(f"{SVG}circle")
    ]
    assert circles == [(2.5, 0.0)]
    (d,) = layer_paths(fresh / "case-ii.svg", 3)
    (seg,), _, _ = parse_path(d)
    np.testing.assert_allclose(seg, [[0, 0], [2, -2], [10 / 3, 2], [4, 0]], atol=1e-3)
