"""What the readers make: the data model of an input curve, its errors and limits.

Notation: ``p`` points ``(n, 2)``, ``m`` given tangents ``(n, 2)``, ``t``
tension per point ``(n,)``; bias is per segment (entry ``i`` sets the segment
leaving point ``i``).  Errors are :class:`InputError`, one line naming the
file and the place.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

Array = NDArray[np.float64]

MAX_INPUT_BYTES = 1 << 30  # 1 GiB: the caller checks with check_size before reading
MAX_POINTS = 20_000_000  # points per input, all curves together
MAX_LINES = 25_000_000  # lines of text, or JSON arrays, checked before parsing
MAX_COLUMNS = 1000  # fields per text row
MAX_DEPTH = 64  # JSON nesting
FORMATS = ("auto", "csv", "json", "geojson")


@dataclass(eq=False)
class Unit:
    """Rings drawn as one: a polygon with its holes, a MultiPolygon, a CSV or JSON ``shape``.

    One ``<path>`` (``fill-rule="evenodd"``: holes stay open) and one line of
    ``path``.  ``name`` is the shape's (a Feature's name, a ``shape`` value),
    else its first ring's; ``kind`` is ``"Polygon"`` (one exterior ring) or
    ``"MultiPolygon"``.
    """

    name: str
    kind: str


EXTERIOR, INTERIOR = "exterior", "interior"


@dataclass(eq=False)
class InputCurve:
    """One curve read from the input, validated and ready for :func:`spline.build`.

    A ring of a polygon has its ``unit``, its ``role`` (``"exterior"`` or
    ``"interior"``: a hole) and ``part``, the number of its polygon within the
    unit (0 for a Polygon; the holes of part ``k`` follow its exterior ring).
    """

    name: str
    points: Array
    closed: bool
    tangents: Array | None
    tension: Array | None
    bias: Array | None
    source: str
    place: str
    unit: Unit | None = None
    role: str | None = None
    part: int = 0


@dataclass(eq=False)
class ReadOptions:
    """What the command line says about the input."""

    input_format: str = "auto"
    x: str | None = None
    y: str | None = None
    closed: bool | None = None
    need_tangents: bool = False
    strict: bool = False
    """A curve of a collection that cannot be built fails the input (else: left out)."""


class InputError(Exception):
    """Bad input; ``str(err)`` is the whole one-line message.

    ``place`` is ``None``, a text position ``"3"`` or ``"3:2"`` (line, column;
    ``InputCurve.place``'s ``"line 3"`` too), or a JSON path ``"$.features[0]"``.
    """

    absent = False
    """A geometry with no curve (null, empty, a Point): in a collection, nothing to draw."""

    def __init__(self, source: str, place: str | None, message: str):
        if place is not None and place.startswith("line "):
            place = place[5:]
        self.source, self.place = source, place
        self.message = message.replace("\n", "\\n")
        where = source.replace("\n", "\\n")
        if place is None:
            text = f"{where}: {self.message}"
        elif place.startswith("$"):
            text = f"{where}: {place}: {self.message}"
        else:
            text = f"{where}:{place}: {self.message}"
        super().__init__(text)


@dataclass
class Raw:
    """A curve as a reader found it, before names, closing and counts.

    ``where`` is the error place of the curve; ``hole`` is ``(index of the
    outer ring's Raw, hole number)`` for a Polygon hole; ``absent`` says why a
    feature gives no curve (a null geometry): the message it fails with.
    ``unit`` numbers the rings drawn as one (the same number: the same
    :class:`Unit`), ``unit_name`` names it and ``unit_kind`` is its GeoJSON
    type (``Polygon``, ``MultiPolygon``), ``role`` and ``part`` are as in
    :class:`InputCurve`; ``shape`` is a CSV or JSON shape's name, whose roles
    come from how its rings nest (:mod:`cli.read.finish`).
    """

    points: Array
    where: str
    name: str | None = None
    closed: bool | None = None
    tangents: Array | None = None
    tension: Array | None = None
    bias: Array | None = None
    hole: tuple[int, int] | None = None
    absent: str | None = None
    unit: int | None = None
    unit_name: str | None = None
    unit_kind: str | None = None
    role: str | None = None
    part: int = 0
    shape: str | None = None


POINTS = ("Point", "MultiPoint")  # GeoJSON geometries with no curve, kept as they came
CURVES = ("LineString", "MultiLineString", "Polygon", "MultiPolygon")  # GeoJSON's with curves
GEOJSON_TYPES = (*CURVES, "GeometryCollection", *POINTS, "Feature", "FeatureCollection")


@dataclass(eq=False)
class Geometry:
    """A GeoJSON geometry as read, its positions replaced by the numbers of its curves.

    ``parts`` nests like ``coordinates`` without the positions: a LineString
    is one raw index, a MultiLineString or a Polygon a list of them, a
    MultiPolygon a list of lists; a GeometryCollection's ``parts`` are
    Geometry objects; an empty geometry's are ``[]``; a Point's or a
    MultiPoint's (:data:`POINTS`) its positions' x and y ``(n, 2)``.
    ``members`` are its foreign members (all but ``type``, ``coordinates``,
    ``geometries`` and ``bbox``), written back as they came.
    """

    kind: str
    parts: Any
    members: dict[str, Any] | None = None


@dataclass(eq=False)
class Feature:
    """A GeoJSON feature as read: its members but ``geometry`` and ``bbox`` (``members``;
    None for a bare geometry), and its geometry (None: a null geometry)."""

    members: dict[str, Any] | None
    geometry: Geometry | None
    where: str = "$"
    """The feature's place in the document."""


class Curves(list[InputCurve]):
    """An input's curves, and ``left_out``: the errors of the curves of a collection that
    could not be built and were left out (:mod:`cli.read.finish`).

    ``features`` is a GeoJSON input's structure (None for other formats) and
    ``by_raw`` the curve of each raw index it names (None: left out).
    """

    def __init__(
        self,
        curves: list[InputCurve],
        left_out: list[InputError],
        features: list[Feature] | None = None,
        by_raw: list[InputCurve | None] | None = None,
    ) -> None:
        super().__init__(curves)
        self.left_out = left_out
        self.features = features
        self.by_raw = by_raw or []
        self.members: dict[str, Any] = {}
        """A GeoJSON FeatureCollection's own members (not ``type``, ``features``, ``bbox``)."""


def check_size(source: str, nbytes: int) -> None:
    """Raise :class:`InputError` when an input of ``nbytes`` is over the limit."""
    if nbytes > MAX_INPUT_BYTES:
        raise InputError(
            source, None, f"{nbytes} bytes, more than the limit of {MAX_INPUT_BYTES} (1 GiB)"
        )
