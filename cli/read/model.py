"""What the readers make: the data model of an input curve, its errors and limits.

Notation: ``p`` points ``(n, 2)``, ``m`` given tangents ``(n, 2)``, ``t``
tension per point ``(n,)``; bias is per segment (entry ``i`` sets the segment
leaving point ``i``).  Errors are :class:`InputError`, one line naming the
file and the place.
"""

from __future__ import annotations

from dataclasses import dataclass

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
class InputCurve:
    """One curve read from the input, validated and ready for :func:`spline.build`."""

    name: str
    points: Array
    closed: bool
    tangents: Array | None
    tension: Array | None
    bias: Array | None
    source: str
    place: str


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


class Curves(list[InputCurve]):
    """An input's curves, and ``left_out``: the errors of the curves of a collection that
    could not be built and were left out (:mod:`cli.read.finish`)."""

    def __init__(self, curves: list[InputCurve], left_out: list[InputError]) -> None:
        super().__init__(curves)
        self.left_out = left_out


def check_size(source: str, nbytes: int) -> None:
    """Raise :class:`InputError` when an input of ``nbytes`` is over the limit."""
    if nbytes > MAX_INPUT_BYTES:
        raise InputError(
            source, None, f"{nbytes} bytes, more than the limit of {MAX_INPUT_BYTES} (1 GiB)"
        )
