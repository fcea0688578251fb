"""Extract the on-curve points of DejaVu Sans glyphs into ``samples/glyph-*.csv``.

Run once, by hand (no make target runs it; its outputs are committed)::

    apt-get install -y fonts-dejavu-core      # if the font is missing
    .venv/bin/pip install fonttools           # only for this script
    .venv/bin/python samples/extract_glyph.py \
        /usr/share/fonts/truetype/dejavu/DejaVuSans.ttf samples

A TrueType contour is a closed run of points, each flagged on-curve or
off-curve (quadratic control points).  Only the explicit on-curve points are
kept (no implied midpoints, no control points): the spline is asked to
rebuild the letter from the points a type designer placed on the outline.
Coordinates are font units (2048 per em), y up; each contour is one closed
curve (its first point repeated at the end), named by the ``curve`` column;
a glyph of several contours also has a ``shape`` column (the character), so
that its contours are drawn as one shape, with the counters open.

Notation: ``p`` points (font units).
"""

from __future__ import annotations

import sys
from pathlib import Path

from fontTools.ttLib import TTFont

# character -> which contours to keep (None: all of them)
GLYPHS = {"S": None, "B": None}


def contours(font: TTFont, char: str) -> list[list[tuple[int, int]]]:
    """The on-curve points of every contour of the glyph of ``char``."""
    name = font.getBestCmap()[ord(char)]
    glyf = font["glyf"]
    coordinates, ends, flags = glyf[name].getCoordinates(glyf)
    result, start = [], 0
    for end in ends:
        p = [tuple(coordinates[j]) for j in range(start, end + 1) if flags[j] & 1]
        result.append([(int(x), int(y)) for x, y in p])
        start = end + 1
    return result


def write(char: str, rings: list[list[tuple[int, int]]], folder: Path) -> None:
    lines = [f"# DejaVu Sans '{char}': on-curve points of each contour (see SOURCES.md)"]
    shape = len(rings) > 1
    lines.append("shape,curve,x,y" if shape else "curve,x,y")
    head = f"{char}," if shape else ""
    for j, p in enumerate(rings):
        lines.extend(f"{head}{char}-{j + 1},{x},{y}" for x, y in [*p, p[0]])
    (folder / f"glyph-{char}.csv").write_text("\n".join(lines) + "\n", encoding="utf-8")
    print(f"glyph-{char}.csv: {len(rings)} contours, {sum(len(r) for r in rings)} points")


def main(font_path: str, folder: str) -> None:
    font = TTFont(font_path)
    for char, keep in GLYPHS.items():
        rings = contours(font, char)
        write(char, rings if keep is None else [rings[j] for j in keep], Path(folder))


if __name__ == "__main__":
    main(*sys.argv[1:])
