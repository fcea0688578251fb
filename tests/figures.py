"""The README's figures, regenerated from scratch with the ``cardinal`` command line.

Usage: ``.venv/bin/python tests/figures.py OUTDIR`` (``make figures`` runs it into
``build/figures``; the README shows the copies committed in ``samples/figures``).

Every curve, node and bounding box comes from a ``cardinal`` subprocess, as in
a user's Makefile: ``cardinal path`` gives the path data of each layer (y
negated, as ``svg`` writes it), ``cardinal sample`` the points marked at
``s = 1/2``.  This script only writes the small inputs into ``OUTDIR/inputs``
and stacks the layers into one SVG (a colour and dash per layer, a legend
above the drawing, the box of every Bezier control point plus a margin).  It prints every
command it runs, by figure.  Same inputs, same bytes.

Notation: ``p`` points, ``t`` tension, ``s`` segment parameter.
"""

from __future__ import annotations

import csv
import io
import re
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path
from xml.sax.saxutils import escape

REPO = Path(__file__).resolve().parent.parent
CARDINAL = str(Path(sys.executable).parent / "cardinal")
WIDTH = 640  # pixels
COMMAND = re.compile(r"[MCQ][^MCQZ]*")
NUMBER = re.compile(r"-?[0-9]+(?:\.[0-9]+)?")

# the small inputs: (name, text); tx,ty are the given tangents T0, T1
INPUTS = {
    # case i: x T0 + y T1 = C with T0 = (1, 2), T1 = (1, -1), C = (4, 0): x = 4/3, y = 8/3
    "case-i.csv": "x,y,tx,ty\n0,0,1,2\n4,0,1,-1\n",
    "case-i-triangle.csv": "x,y\n0,0\n1.3333333333333333,2.6666666666666665\n4,0\n",
    # case ii: T0 = (1, 1), T1 = (1, 3): y = -2 < 0; mirrored T0 = (1, -1): x' = 3, y' = 1
    "case-ii.csv": "x,y,tx,ty\n0,0,1,1\n4,0,1,3\n",
    "case-ii-tangent.csv": "x,y\n-0.6,-0.6\n2.4,2.4\n",
    "case-ii-reflected.csv": "x,y\n0,0\n3,-3\n4,0\n",
    "case-ii-chord.csv": "x,y\n0,0\n4,0\n",
    "uneven.csv": "x,y\n0,0\n0.5,0.6\n1,0.9\n6,1.4\n6.5,1\n7,0.3\n12,-0.4\n",
    # a trace with noise of 0.8 and a stop (points 18 to 25 at one place, plus noise)
    "noisy.csv": "x,y\n0.04,0.41\n2.48,1.47\n5.53,3.47\n7.97,3.44\n9.8,5.81\n13.41,7.54\n"
    "15.07,9.21\n18.21,9.34\n20.95,11.21\n23.25,13.14\n24.87,14.88\n27.4,15.66\n31.28,15.81\n"
    "34.31,16.34\n34.81,17.63\n37.71,18.23\n41.24,20.07\n43.41,19.39\n46.68,20.29\n"
    "46.06,20.38\n45.35,19.23\n45.6,19.4\n46.63,19.67\n46.92,18.57\n45.7,20.25\n46.04,19.36\n"
    "65.12,18.69\n68.36,17.82\n70.97,16.26\n75.56,14.99\n76.19,14.64\n78.03,13.72\n"
    "82.07,12.34\n83.94,11.26\n86.64,9.76\n89.08,9.13\n91.97,8.01\n94.18,5.58\n96.87,4.67\n"
    "100.88,3.41\n",
}

# figures drawn by ``cardinal svg`` alone (its overlays): name -> arguments (without -o)
GREECE = str(REPO / "samples" / "greece.json")
DIRECT = {
    "natural-vs-catmull-rom": [
        "svg",
        str(REPO / "samples" / "glyph-S.csv"),
        "--compare",
        "none",
        "--show",
        "points",
    ],  # fmt: skip
    "overlays": ["svg", str(REPO / "samples" / "glyph-B.csv"), "--show", "points,comb"],
    "glyph-filled": [
        "svg",
        str(REPO / "samples" / "glyph-B.csv"),
        "--fill",
        "#1f77b4",
        "--height",
        "200",
    ],  # fmt: skip
    "coast-before": ["svg", GREECE, "--show", "intersections"],
    "coast-after": ["svg", GREECE, "--keep-simple", "--show", "relaxed,intersections"],
}


@dataclass(frozen=True)
class Layer:
    """One curve drawing: its input, the ``cardinal`` options, the style and the legend label."""

    source: str
    options: tuple[str, ...]
    colour: str
    label: str
    dash: str = ""
    width: float = 1.0  # in units of the figure's base stroke width
    nodes: bool = False  # mark the input points
    middles: bool = False  # mark B(1/2) of every segment instead of drawing the curve


def source(name: str, folder: Path) -> str:
    return str(folder / "inputs" / name) if name in INPUTS else str(REPO / "samples" / name)


def figures() -> dict[str, tuple[str, list[Layer]]]:
    """Figure name -> (title, layers, drawn in order)."""
    grey, given = "#999999", ("--tangents", "given")
    tensions = [("1", "#1f77b4"), ("2", "#000000"), ("3", "#2ca02c"), ("6", "#d62728")]
    case_i = [Layer("case-i-triangle.csv", ("--tension", "0"), grey, "tangent triangle", "4 3")]
    case_i += [
        Layer("case-i.csv", (*given, "--tension", t), c, f"natural, t = {t}") for t, c in tensions
    ]
    convex_none = ("--bias", "none", "--tension", "1")
    return {
        "case-i": ("Figure 1a: a case i segment", case_i),
        "case-ii": (
            "Figure 1b: a case ii segment",
            [
                Layer("case-ii-chord.csv", ("--tension", "0"), grey, "chord", width=0.8),
                Layer("case-ii-tangent.csv", ("--tension", "0"), grey, "T0", "4 3"),
                Layer(
                    "case-ii-reflected.csv",
                    ("--tension", "0"),
                    "#1f77b4",
                    "T0 mirrored in the chord, T1",
                    "4 3",
                ),
                Layer("case-ii.csv", given, "#000000", "natural, t = 2"),
                Layer(
                    "case-ii.csv",
                    given,
                    "#d62728",
                    "the chord crossing, s = 1/2",
                    middles=True,
                ),
            ],
        ),
        "convex": (
            "A convex polygon: natural bias against none",
            [
                Layer("unbiased-nonconvex.csv", ("--tension", "0"), grey, "polygon", nodes=True),
                Layer("unbiased-nonconvex.csv", convex_none, "#ff7f0e", "bias none, t = 1", "6 4"),
                Layer("unbiased-nonconvex.csv", (), "#000000", "natural, t = 2"),
            ],
        ),
        "uneven": (
            "Unevenly spaced points: natural bias against none",
            [
                Layer("uneven.csv", ("--tension", "0"), grey, "points", nodes=True),
                Layer("uneven.csv", convex_none, "#ff7f0e", "bias none, t = 1", "6 4"),
                Layer("uneven.csv", (), "#000000", "natural, t = 2"),
            ],
        ),
        "outline": (
            "DejaVu Sans 'S', on-curve points only",
            [
                Layer("glyph-S.csv", ("--tension", "0"), grey, "points", nodes=True, width=0.6),
                Layer("glyph-S.csv", convex_none, "#ff7f0e", "bias none, t = 1", "6 4"),
                Layer("glyph-S.csv", (), "#000000", "natural, t = 2"),
            ],
        ),
        "noisy-trace": (
            "A noisy trace with a stop: unbounded, bounded, simplified within 1.5",
            [
                Layer("noisy.csv", ("--tension", "0"), grey, "points", nodes=True, width=0.6),
                Layer("noisy.csv", ("--bound", "none"), "#ff7f0e", "natural, unbounded", "6 4"),
                Layer("noisy.csv", (), "#1f77b4", "natural, bound 2 (the default)", "2 2"),
                Layer("noisy.csv", ("--simplify", "1.5"), "#000000", "--simplify 1.5"),
            ],
        ),
        "tension": (
            "Tension landmarks on one closed curve",
            [Layer("hexagon.csv", ("--tension", "0"), grey, "t = 0: the polygon", nodes=True)]
            + [Layer("hexagon.csv", ("--tension", t), c, f"t = {t}") for t, c in tensions],
        ),
    }


def run(args: list[str], log: list[str]) -> str:
    """``cardinal ARGS``'s stdout; the command is logged relative to the repository."""
    log.append(" ".join(["cardinal", *(shorten(a) for a in args)]))
    done = subprocess.run([CARDINAL, *args], capture_output=True, text=True, check=False)
    if done.returncode != 0:
        raise SystemExit(f"figures: cardinal {' '.join(args)}: {done.stderr.strip()}")
    return done.stdout


def shorten(arg: str) -> str:
    for base, shown in ((REPO / "samples", "samples"), (Path.cwd(), ".")):
        if arg.startswith(str(base) + "/"):
            return shown + arg[len(str(base)) :]
    return arg


def drawn_layer(layer: Layer, folder: Path) -> tuple[list[str], list[float], list[str]]:
    """The layer's SVG elements, its drawn box [x0, y0, x1, y1] (y down), the commands run.

    The box is that of the Bezier control points, which contains the curve.
    """
    log: list[str] = []
    path = source(layer.source, folder)
    elements, pairs, marks = [], [], set()
    if layer.middles:  # B(1/2) of every segment: the odd rows of two samples per segment
        every = ["sample", "-q", "--per-segment", "2", *layer.options, path]
        rows = list(csv.DictReader(io.StringIO(run(every, log))))[1::2]
        marks = {(float(r["x"]), -float(r["y"])) for r in rows}
    else:
        for d in run(["path", "-q", *layer.options, path], log).splitlines():
            elements.append(f'<path d="{escape(d)}"/>')
            commands = [[float(v) for v in NUMBER.findall(c)] for c in COMMAND.findall(d)]
            pairs += [(c[j], c[j + 1]) for c in commands for j in range(0, len(c), 2)]
            if layer.nodes:  # the last pair of every command is a point of the input
                marks |= {(c[-2], c[-1]) for c in commands}
    elements += [f'<circle cx="{num(x)}" cy="{num(y)}" r="@R"/>' for x, y in sorted(marks)]
    pairs += sorted(marks)
    box = [min(x for x, _ in pairs), min(y for _, y in pairs)]
    box += [max(x for x, _ in pairs), max(y for _, y in pairs)]
    return elements, box, log


def num(v: float) -> str:
    text = f"{v:.6g}"
    return "0" if text == "-0" else text


def compose(title: str, layers: list[Layer], drawn: list[tuple[list[str], list[float]]]) -> str:
    """One SVG: the layers in order over the union of their boxes, a legend above."""
    x0 = min(b[0] for _, b in drawn)
    y0 = min(b[1] for _, b in drawn)
    x1 = max(b[2] for _, b in drawn)
    y1 = max(b[3] for _, b in drawn)
    extent = max(x1 - x0, y1 - y0)
    stroke, margin = extent / 300, extent / 20
    # the legend is drawn in pixels (text at tiny user sizes renders badly), 22 px a row
    px = (x1 - x0 + 2 * margin) / WIDTH
    top = y0 - margin - px * 22 * len(layers)
    vw, vh = x1 - x0 + 2 * margin, y1 + margin - top
    head = [
        f'<svg xmlns="http://www.w3.org/2000/svg" width="{WIDTH}" '
        f'height="{round(WIDTH * vh / vw)}" viewBox="{num(x0 - margin)} {num(top)} '
        f'{num(vw)} {num(vh)}">',
        f"<title>{escape(title)}</title>",
        f'<rect x="{num(x0 - margin)}" y="{num(top)}" width="{num(vw)}" height="{num(vh)}" '
        'fill="#ffffff"/>',
    ]
    body = []
    legend = [
        f'<g class="legend" transform="translate({num(x0)} {num(top)}) scale({num(px)})" '
        'font-family="sans-serif" font-size="14">'
    ]
    for j, (layer, (elements, _)) in enumerate(zip(layers, drawn, strict=True)):
        body.append(f'<g class="layer-{j}" fill="none" {style(layer, stroke)}>')
        body += [e.replace("@R", num(stroke * 2.5)) for e in elements]
        body.append("</g>")
        y = 22 * j + 16
        legend.append(
            f'<line x1="0" y1="{y - 5}" x2="28" y2="{y - 5}" {style(layer, 1.5 / layer.width)}/>'
            f'<text x="36" y="{y}">{escape(layer.label)}</text>'
        )
    legend.append("</g>")
    return "\n".join([*head, *body, *legend, "</svg>"]) + "\n"


def style(layer: Layer, unit: float) -> str:
    """Stroke attributes: colour, width (``layer.width`` units), dashes in stroke widths."""
    width = unit * layer.width
    text = f'stroke="{layer.colour}" stroke-width="{num(width)}" stroke-linejoin="round"'
    if layer.dash:
        text += f' stroke-dasharray="{" ".join(num(float(v) * width) for v in layer.dash.split())}"'
    return text


def main(out: str) -> None:
    folder = Path(out)
    (folder / "inputs").mkdir(parents=True, exist_ok=True)
    for name, text in INPUTS.items():
        (folder / "inputs" / name).write_text(text, encoding="utf-8")
    for name, args in DIRECT.items():  # figures that are one ``cardinal svg`` command
        log: list[str] = []
        run([*args, "-o", str(folder / f"{name}.svg")], log)
        print(f"{name}.svg:\n  {log[0]}")
    plan = figures()
    tasks = [layer for _, layers in plan.values() for layer in layers]
    # independent subprocesses: a few at a time, the results kept in plan order
    with ThreadPoolExecutor(max_workers=4) as pool:
        done = iter(list(pool.map(lambda layer: drawn_layer(layer, folder), tasks)))
    for name, (title, layers) in plan.items():
        drawn = [next(done) for _ in layers]
        svg = compose(title, layers, [(e, b) for e, b, _ in drawn])
        (folder / f"{name}.svg").write_text(svg, encoding="utf-8")
        print(f"{name}.svg:")
        print("\n".join(f"  {cmd}" for cmd in dict.fromkeys(c for *_, log in drawn for c in log)))


if __name__ == "__main__":
    if len(sys.argv) != 2:
        raise SystemExit("usage: figures.py OUTDIR")
    main(sys.argv[1])
