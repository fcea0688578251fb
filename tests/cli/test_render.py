"""A real renderer: ``cardinal svg`` documents drawn by rsvg-convert, read back pixel by pixel.

Points of ``cardinal sample`` must land on drawn (dark, opaque) pixels; every
pixel farther than the half stroke plus two pixels from the independent
reference curve (``paper_reference``, densely sampled) must stay transparent.
User coordinates map to pixels through the SVG's viewBox (y negated unless
``--y-down``).  The PNG files are decoded here with zlib (filters 0-4, 8-bit
RGB/RGBA, no interlace); the decoder is checked on images it did not make.

rsvg-convert is Debian's ``librsvg2-bin``; ``make test`` installs it when
missing, and this module is skipped without it.
"""

from __future__ import annotations

import csv
import io
import re
import shutil
import struct
import subprocess
import zlib
from xml.etree import ElementTree

import numpy as np
import paper_reference as R
import pytest
from conftest import SAMPLE_NAMES, SAMPLES, bezier_points, invoke, sample_curves

RSVG = shutil.which("rsvg-convert")
pytestmark = pytest.mark.skipif(
    RSVG is None, reason="rsvg-convert not found (apt-get install librsvg2-bin, or make test)"
)
SIGNATURE = b"\x89PNG\r\n\x1a\n"


# ----------------------------------------------------------------------------- PNG


def _unfilter_row(kind: int, line: np.ndarray, prev: np.ndarray, bpp: int) -> np.ndarray:
    if kind == 0:
        return line
    if kind == 1:  # Sub: a running sum along the row, per channel
        return np.cumsum(line.reshape(-1, bpp), axis=0).ravel() % 256
    if kind == 2:
        return (line + prev) % 256
    cur, up = line.tolist(), prev.tolist()
    for x in range(len(cur)):  # Average and Paeth depend on the pixel just decoded
        a = cur[x - bpp] if x >= bpp else 0
        b, c = up[x], (up[x - bpp] if x >= bpp else 0)
        if kind == 3:
            cur[x] = (cur[x] + (a + b) // 2) & 255
            continue
        p = a + b - c
        pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
        cur[x] = (cur[x] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
    return np.array(cur, dtype=np.int64)


def decode_png(data: bytes) -> np.ndarray:
    """An 8-bit RGBA (or RGB, made opaque) PNG as an ``(h, w, 4)`` uint8 array."""
    assert data[:8] == SIGNATURE, "not a PNG"
    pos, idat, header = 8, [], None
    while pos < len(data):
        n, kind = struct.unpack(">I4s", data[pos : pos + 8])
        body = data[pos + 8 : pos + 8 + n]
        assert zlib.crc32(kind + body) == struct.unpack(">I", data[pos + 8 + n : pos + 12 + n])[0]
        pos += 12 + n
        if kind == b"IHDR":
            header = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat.append(body)
        elif kind == b"IEND":
            break
    assert header is not None
    w, h, depth, colour, _, _, interlace = header
    assert depth == 8 and colour in (2, 6) and interlace == 0, header
    bpp = 4 if colour == 6 else 3
    rows = np.frombuffer(zlib.decompress(b"".join(idat)), np.uint8).reshape(h, w * bpp + 1)
    out = np.empty((h, w * bpp), np.uint8)
    prev = np.zeros(w * bpp, np.int64)
    for r in range(h):
        prev = _unfilter_row(int(rows[r, 0]), rows[r, 1:].astype(np.int64), prev, bpp)
        out[r] = prev
    image = out.reshape(h, w, bpp)
    if bpp == 3:
        image = np.concatenate([image, np.full((h, w, 1), 255, np.uint8)], axis=2)
    return image


def _paeth(a: np.ndarray, b: np.ndarray, c: np.ndarray) -> np.ndarray:
    p = a + b - c
    pa, pb, pc = np.abs(p - a), np.abs(p - b), np.abs(p - c)
    return np.where((pa <= pb) & (pa <= pc), a, np.where(pb <= pc, b, c))


def encode_png(image: np.ndarray, filters: list[int]) -> bytes:
    """RGBA ``image`` with the given filter per row (forward filters, written from the spec)."""
    h, w, _ = image.shape
    raw = image.reshape(h, w * 4).astype(np.int64)
    up = np.vstack([np.zeros((1, w * 4), np.int64), raw[:-1]])
    left = np.hstack([np.zeros((h, 4), np.int64), raw[:, :-4]])
    upleft = np.hstack([np.zeros((h, 4), np.int64), up[:, :-4]])
    predictors = [0 * raw, left, up, (left + up) // 2, _paeth(left, up, upleft)]
    body = b"".join(
        bytes([f]) + ((raw[r] - predictors[f][r]) % 256).astype(np.uint8).tobytes()
        for r, f in enumerate(filters)
    )

    def chunk(kind: bytes, data: bytes) -> bytes:
        return (
            struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))
        )

    header = struct.pack(">IIBBBBB", w, h, 8, 6, 0, 0, 0)
    return (
        SIGNATURE
        + chunk(b"IHDR", header)
        + chunk(b"IDAT", zlib.compress(body))
        + chunk(b"IEND", b"")
    )


def test_png_decoder_on_every_filter():
    rng = np.random.default_rng(7)
    image = rng.integers(0, 256, size=(10, 7, 4), dtype=np.uint8)
    filters = [0, 1, 2, 3, 4, 4, 3, 2, 1, 0]
    np.testing.assert_array_equal(decode_png(encode_png(image, filters)), image)


def test_png_decoder_on_an_rsvg_image():
    svg = (
        b'<svg xmlns="http://www.w3.org/2000/svg" width="6" height="4">'
        b'<rect x="2" y="1" width="3" height="2" fill="#ff0000"/></svg>'
    )
    image = decode_png(render(svg))
    assert image.shape == (4, 6, 4)
    inside = np.zeros((4, 6), bool)
    inside[1:3, 2:5] = True
    assert np.all(image[inside] == [255, 0, 0, 255])
    assert np.all(image[~inside][:, 3] == 0)


# ----------------------------------------------------------------------------- rendering


def render(svg: bytes) -> bytes:
    assert RSVG is not None
    done = subprocess.run([RSVG, "--format", "png"], input=svg, capture_output=True, timeout=60)
    assert done.returncode == 0, done.stderr
    return done.stdout


class Frame:
    """User coordinates to pixel coordinates, from the SVG's viewBox and the PNG's size."""

    def __init__(self, svg: bytes, image: np.ndarray, y_down: bool = False) -> None:
        root = ElementTree.fromstring(svg)
        self.vx, self.vy, self.vw, self.vh = (float(v) for v in root.attrib["viewBox"].split())
        self.width = float(root.attrib["width"])
        self.scale = self.width / self.vw
        self.flip = 1.0 if y_down else -1.0
        group = root.find("{http://www.w3.org/2000/svg}g")
        assert group is not None
        # the curves' group may magnify tiny drawings: transform="scale(k)"
        zoom = re.fullmatch(r"scale\(([0-9.]+)\)", group.attrib.get("transform", "scale(1)"))
        assert zoom is not None
        self.zoom = float(zoom.group(1))
        self.stroke = float(group.attrib["stroke-width"]) * self.zoom * self.scale  # in pixels
        h, w, _ = image.shape
        assert w == round(self.width) and abs(h - self.vh * self.scale) <= 1

    def pixels(self, points: np.ndarray) -> np.ndarray:
        """Pixel (column, row) coordinates, continuous: pixel j covers [j, j + 1)."""
        x = (points[:, 0] * self.zoom - self.vx) * self.scale
        y = (self.flip * points[:, 1] * self.zoom - self.vy) * self.scale
        return np.column_stack([x, y])


def sampled(source: str, *options: str, stdin: str | None = None) -> np.ndarray:
    run = invoke(
        ["sample", source, "--per-segment", "24", "--precision", "17", "-q", *options], stdin
    )
    assert run.code == 0, run.err
    return np.array([[float(r["x"]), float(r["y"])] for r in csv.DictReader(io.StringIO(run.text))])


def near_mask(curves: list, frame: Frame, shape: tuple[int, int], reach: float) -> np.ndarray:
    """Pixels within ``reach`` pixels of the reference curves (dense: under half a pixel apart)."""
    dense = []
    for points, closed in curves:
        segments, _ = R.natural_segments(R.fractions(points), closed)
        seg = np.array(R.as_floats(segments))
        dense.append(bezier_points(seg, np.linspace(0, 1, 4097)).reshape(-1, 2))
    px = frame.pixels(np.concatenate(dense))
    mask = np.zeros(shape, bool)
    r = int(np.ceil(reach))
    cols, rows = np.floor(px[:, 0]).astype(int), np.floor(px[:, 1]).astype(int)
    for dr in range(-r, r + 1):
        for dc in range(-r, r + 1):
            if dr * dr + dc * dc <= (r + 1) ** 2:
                rr, cc = rows + dr, cols + dc
                ok = (rr >= 0) & (rr < shape[0]) & (cc >= 0) & (cc < shape[1])
                mask[rr[ok], cc[ok]] = True
    return mask


def alpha_near(image: np.ndarray, px: np.ndarray) -> np.ndarray:
    """The largest alpha of the 3 x 3 pixels around each point."""
    cols, rows = np.floor(px[:, 0]).astype(int), np.floor(px[:, 1]).astype(int)
    h, w = image.shape[:2]
    best = np.zeros(len(px), np.int64)
    for dr in (-1, 0, 1):
        for dc in (-1, 0, 1):
            r, c = np.clip(rows + dr, 0, h - 1), np.clip(cols + dc, 0, w - 1)
            best = np.maximum(best, image[r, c, 3])
    return best


@pytest.mark.parametrize("name", SAMPLE_NAMES)
def test_sampled_points_are_drawn_and_far_pixels_are_not(name):
    source = str(SAMPLES / name)
    svg = invoke(["svg", source, "-q"]).out
    image = decode_png(render(svg))
    frame = Frame(svg, image)
    px = frame.pixels(sampled(source))
    h, w = image.shape[:2]
    margin = 0.5  # every sample inside the picture, not on its very edge
    assert px[:, 0].min() > margin and px[:, 1].min() > margin
    assert px[:, 0].max() < w - margin and px[:, 1].max() < h - margin
    # the default stroke (1/500 of the larger side, 1.6 px at 800 px) is dark and visible
    assert 1.0 <= frame.stroke <= 2.5
    assert alpha_near(image, px).min() >= 160
    on = image[..., 3] > 0
    assert np.all(image[on][:, :3] == 0)  # black, antialiased by alpha only
    far = ~near_mask(sample_curves(name), frame, (h, w), frame.stroke / 2 + 2)
    assert not np.any(on & far), f"{np.count_nonzero(on & far)} pixels drawn far from the curve"


def test_y_down_and_an_explicit_size(tmp_path):
    source = str(SAMPLES / "zigzag.csv")
    svg = invoke(["svg", source, "--y-down", "--width", "300", "--stroke-width", "0.05"]).out
    image = decode_png(render(svg))
    assert image.shape[1] == 300
    frame = Frame(svg, image, y_down=True)
    assert frame.stroke == pytest.approx(0.05 * 300 / frame.vw)
    px = frame.pixels(sampled(source))
    assert alpha_near(image, px).min() >= 160
    far = ~near_mask(sample_curves("zigzag.csv"), frame, image.shape[:2], frame.stroke / 2 + 2)
    assert not np.any((image[..., 3] > 0) & far)
    # the flipped curve is not what is drawn: the zigzag is not symmetric about a horizontal
    flipped = Frame(svg, image, y_down=False)
    flipped.vy = -(frame.vy + frame.vh)
    assert alpha_near(image, flipped.pixels(sampled(source))).min() == 0


def test_fill_and_stroke_colours():
    source = str(SAMPLES / "hexagon.csv")
    ((points, _),) = sample_curves("hexagon.csv")
    centre = np.array([np.mean(points, axis=0)])
    plain = invoke(["svg", source]).out
    image = decode_png(render(plain))
    col, row = np.floor(Frame(plain, image).pixels(centre)[0]).astype(int)
    assert image[row, col, 3] == 0  # no fill: the inside is empty
    coloured = invoke(["svg", source, "--fill", "#ff0000", "--stroke", "blue"]).out
    image = decode_png(render(coloured))
    frame = Frame(coloured, image)
    col, row = np.floor(frame.pixels(centre)[0]).astype(int)
    assert image[row, col].tolist() == [255, 0, 0, 255]
    px = frame.pixels(sampled(source))
    cols, rows = np.floor(px[:, 0]).astype(int), np.floor(px[:, 1]).astype(int)
    blue = image[rows, cols]
    # on the stroke, mostly blue: an antialiased 1.6 px line lets some red fill through
    assert np.all(blue[:, 2] >= 128) and np.all(blue[:, 0] <= 128) and np.all(blue[:, 1] == 0)


@pytest.mark.parametrize(
    "scale",
    [1e-6, 1e-2, 1e6],
)
def test_visible_at_any_scale(scale):
    ((points, closed),) = sample_curves("hexagon.csv")
    scaled = [(x * scale, y * scale) for x, y in points]
    text = "".join(f"{x!r},{y!r}\n" for x, y in scaled)
    svg = invoke(["svg", "--closed"], text).out
    image = decode_png(render(svg))
    frame = Frame(svg, image)
    assert 1.0 <= frame.stroke <= 2.5
    assert alpha_near(image, frame.pixels(sampled("-", "--closed", stdin=text))).min() >= 160
    far = ~near_mask([(scaled, True)], frame, image.shape[:2], frame.stroke / 2 + 2)
    assert not np.any((image[..., 3] > 0) & far)
