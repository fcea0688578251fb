"""JSON input: ``[[x, y], ...]``, curve objects, lists of curve objects.

Notation: ``p`` points ``(n, 2)``, ``m`` given tangents ``(n, 2)``, ``t``
tension per point; ``bias`` per segment (entry ``i`` sets the segment leaving
point ``i``).

Decisions:

* A curve object is ``{"points": [[x, y], ...]}`` with optional ``"name"``
  (string), ``"closed"`` (true/false), ``"tension"`` and ``"bias"`` (one
  number per point) and ``"tangents"`` (``[[tx, ty], ...]``, read only with
  ``need_tangents``); other keys are ignored.  A point is exactly ``[x, y]``.
* ``"shape"`` (a string): curve objects of one shape are the rings of one
  :class:`~cli.read.model.Unit`, closed (``"closed": false`` is refused), as
  the CSV ``shape`` column.
* Numbers: booleans are not numbers; NaN, Infinity and overflow are errors.
* Nesting deeper than ``MAX_DEPTH`` is refused before parsing.
* Speed: a plain ``[[x, y], ...]`` is checked and converted with bytes and
  numpy operations; anything else goes through ``json.loads``, with its
  position lists parsed at once (:mod:`cli.read.coordinates`), unless the
  text must be read as ``json.loads`` alone gives it.
"""

from __future__ import annotations

import json
import math
import sys
from dataclasses import dataclass
from typing import NoReturn

import numpy as np
from numpy.typing import NDArray

from spline.points import MAX_COORDINATE

from ..names import quote
from . import coordinates
from .coordinates import Parsed
from .model import GEOJSON_TYPES, MAX_DEPTH, MAX_LINES, Array, InputError, Raw, ReadOptions

_WS = b" \t\n\r"
_NUMERIC = b"0123456789.eE+-"
_TO_SPACE = bytes.maketrans(b"[],", b"   ")
_IS_NUM = np.zeros(256, dtype=bool)
_IS_NUM[list(_NUMERIC)] = True
_IS_DIGIT = np.zeros(256, dtype=bool)
_IS_DIGIT[list(b"0123456789")] = True
_IS_E = np.zeros(256, dtype=bool)
_IS_E[list(b"eE")] = True
_CLASS = np.zeros(256, dtype=np.uint8)
_CLASS[list(b",.0+")] = [1, 2, 3, 4]


class NonFinite(str):
    """The literals NaN, Infinity, -Infinity, kept to be refused with their place."""


@dataclass(frozen=True)
class Doc:
    """A parsed input: ``value`` is the JSON, or the fast path's ``(n, 2)`` array.

    ``lists`` are the position lists parsed at once, standing in ``value`` as
    :class:`~cli.read.coordinates.Parsed` (:func:`parse`); the readers take
    them where they take positions.
    """

    source: str
    value: object
    has_bool: bool
    lists: list[Parsed] | None = None

    def unread(self) -> bool:
        """Whether a list parsed at once stood where no reader took positions."""
        return self.lists is not None and not all(p.read for p in self.lists)


def fail(doc: Doc, path: str, message: str) -> NoReturn:
    raise InputError(doc.source, path, message)


def describe(value: object) -> str:
    """A JSON value's kind for messages: ``a string 'abc'``, ``an object``..."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if value is None or isinstance(value, NonFinite):
        return "null" if value is None else str(value)
    if isinstance(value, str):
        return f"a string {quote(value)}"
    if isinstance(value, int | float):
        return f"the number {value!r}"
    return "an array" if isinstance(value, list) else "an object"


def parse(source: str, data: bytes, text: str, fast: bool, at_once: bool = True) -> Doc:
    """Parse the input; ``fast`` allows the bare ``[[x, y], ...]`` fast path, ``at_once``
    the position lists parsed at once (:mod:`cli.read.coordinates`)."""
    arrays = data.count(b"[")
    if arrays > MAX_LINES:
        raise InputError(source, None, f"{arrays} JSON arrays, more than the limit of {MAX_LINES}")
    if fast:
        p = _fast_points(data)
        if p is not None:
            return Doc(source, p, False)
    pos, step = coordinates.structure(data)
    deep = _too_deep(pos, step)
    if deep is not None:
        line = data.count(b"\n", 0, deep) + 1
        col = len(data[data.rfind(b"\n", 0, deep) + 1 : deep].decode("utf-8")) + 1
        raise InputError(source, f"{line}:{col}", f"nested deeper than {MAX_DEPTH} levels")
    has_bool = b"true" in data or b"false" in data
    skeleton = coordinates.split(data, pos) if at_once else None
    if skeleton is not None:
        try:
            # as text, as below: json.loads of bytes would drop a byte order mark
            value = json.loads(
                skeleton[0].decode("utf-8"),
                parse_constant=coordinates.hook(skeleton[1], NonFinite),
            )
        except ValueError:  # said as json.loads of the whole text says it
            return parse(source, data, text, False, at_once=False)
        return Doc(source, value, has_bool, skeleton[1])
    try:
        value = json.loads(text, parse_constant=NonFinite)
    except json.JSONDecodeError as exc:
        raise InputError(source, f"{exc.lineno}:{exc.colno}", f"invalid JSON: {exc.msg}") from None
    except RecursionError:
        raise InputError(source, None, f"nested deeper than {MAX_DEPTH} levels") from None
    except ValueError:  # Python's own limit on the digits of an integer
        limit = sys.get_int_max_str_digits()
        raise InputError(
            source, None, f"invalid JSON: an integer of more than {limit} digits"
        ) from None
    return Doc(source, value, has_bool)


def _fast_points(data: bytes) -> Array | None:
    """``[[x, y], ...]`` checked for the JSON grammar without ``json.loads``."""
    s = data.translate(None, _WS)
    if not (s.startswith(b"[[") and s.endswith(b"]]")):
        return None
    n = s.count(b"[") - 1
    if s.translate(None, _NUMERIC) != b"[[" + b",],[" * (n - 1) + b",]]":
        return None
    a = np.frombuffer(s, dtype=np.uint8)
    at = np.flatnonzero(_CLASS[a])  # never the first or last byte: those are brackets
    kind, before, after = _CLASS[a[at]], a[at - 1], a[at + 1]
    comma = kind == 1
    pair = comma & (before != ord("]"))
    # a number on both sides of a comma in a pair, "],[" between pairs: no gap is empty
    if not (_IS_NUM[before[pair]].all() and _IS_NUM[after[pair]].all()):
        return None
    if not (after[comma & ~pair] == ord("[")).all():
        return None
    # ".5", "5.", "05", "+5": numbers that float() takes and JSON does not
    dot, zero, plus = kind == 2, kind == 3, kind == 4
    if not (_IS_DIGIT[before[dot]].all() and _IS_DIGIT[after[dot]].all()):
        return None
    # a zero leads its number after "[", "," or a sign that is not an exponent's
    sign = (before == ord("-")) & ~_IS_E[a[at - 2]]
    lead = ((before == ord("[")) | (before == ord(",")) | sign) & zero & _IS_DIGIT[after]
    if lead.any() or not _IS_E[before[plus]].all():
        return None
    tokens = data.translate(_TO_SPACE).split()
    if len(tokens) != 2 * n:
        return None  # whitespace inside a number
    try:
        p = np.array(tokens, dtype=np.float64).reshape(n, 2)
    except ValueError:
        return None
    return p if np.isfinite(p).all() and np.abs(p).max(initial=0.0) <= MAX_COORDINATE else None


def _too_deep(pos: NDArray[np.int64], step: NDArray[np.int8]) -> int | None:
    """Byte offset of the first bracket nested deeper than ``MAX_DEPTH``."""
    depth = np.cumsum(step, dtype=np.int64)
    over = np.flatnonzero(depth > MAX_DEPTH)
    return int(pos[over[0]]) if len(over) else None


def coordinate(doc: Doc, value: object, path: str) -> float:
    """A JSON number as a coordinate: finite, and within what the library takes (said
    here, with its place)."""
    v = number(doc, value, path)
    if abs(v) > MAX_COORDINATE:
        fail(doc, path, f"beyond +-{MAX_COORDINATE:g}: {v!r}")
    return v


def number(doc: Doc, value: object, path: str) -> float:
    """A JSON number as a finite float."""
    if isinstance(value, int | float) and not isinstance(value, bool):
        try:
            v = float(value)
        except OverflowError:
            v = math.inf
        if math.isfinite(v):
            return v
        fail(doc, path, "number out of range")
    if isinstance(value, NonFinite):
        fail(doc, path, f"not a finite number: {value}")
    fail(doc, path, f"expected a number, got {describe(value)}")


def _plain(doc: Doc, value: list[object]) -> np.ndarray | None:
    """``np.array(value)`` when it is all numbers (numpy turns true into 1: look)."""
    try:
        arr = np.array(value)
    except (ValueError, OverflowError):
        return None
    if arr.dtype.kind not in "iuf":
        return None
    if doc.has_bool and any(
        v is True or v is False for row in value for v in (row if isinstance(row, list) else [row])
    ):
        return None
    return arr


def positions(doc: Doc, value: object, path: str, most: int | None = 2) -> Array:
    """``(n, 2)`` from ``[[x, y, ...], ...]``: 2 to ``most`` numbers each, x, y kept."""
    if isinstance(value, Parsed):
        value.read = True
        if not 2 <= value.array.shape[1] <= (most or value.array.shape[1]):
            fail(doc, path, "expected points [x, y]")  # read again without lists: said exactly
        if value.beyond:  # read again without lists: said with its place
            fail(doc, path, f"a coordinate beyond +-{MAX_COORDINATE:g}")
        return value.array if value.array.shape[1] == 2 else value.array[:, :2].copy()
    if not isinstance(value, list):
        fail(doc, path, f"expected an array of points, got {describe(value)}")
    arr = _plain(doc, value) if value else np.empty((0, 2))
    fits = arr is not None and arr.ndim == 2 and 2 <= arr.shape[1] <= (most or arr.shape[1])
    if fits and arr is not None:
        p = np.ascontiguousarray(arr[:, :2], dtype=np.float64)
        if np.isfinite(p).all() and np.abs(p).max(initial=0.0) <= MAX_COORDINATE:
            return p
    out = np.empty((len(value), 2))
    want = "[x, y]" if most == 2 else "[x, y, ...]"
    for i, point in enumerate(value):
        where = f"{path}[{i}]"
        if not isinstance(point, list) or not 2 <= len(point) <= (most or len(point)):
            got = describe(point) if not isinstance(point, list) else _count(len(point), "value")
            fail(doc, where, f"expected a point {want}, got {got}")
        out[i] = coordinate(doc, point[0], f"{where}[0]"), coordinate(doc, point[1], f"{where}[1]")
        for j, v in enumerate(point[2:], 2):  # z and beyond: dropped, need only be numbers
            if isinstance(v, bool) or not isinstance(v, int | float):
                fail(doc, f"{where}[{j}]", f"expected a number, got {describe(v)}")
    return out


def _count(k: int, noun: str) -> str:
    return f"{k} {noun}{'' if k == 1 else 's'}"


def values(doc: Doc, value: object, path: str, n: int) -> Array:
    """``(n,)`` from an array of ``n`` numbers."""
    if not isinstance(value, list):
        fail(doc, path, f"expected an array of {n} numbers, got {describe(value)}")
    if len(value) != n:
        fail(doc, path, f"expected {_count(n, 'number')} (one per point), got {len(value)}")
    arr = _plain(doc, value) if value else np.empty(0)
    if arr is not None and arr.ndim == 1 and np.isfinite(arr).all():
        return np.asarray(arr, dtype=np.float64)
    return np.array([number(doc, v, f"{path}[{i}]") for i, v in enumerate(value)])


def read(doc: Doc, options: ReadOptions) -> list[Raw]:
    """The curves of a plain JSON document."""
    v = doc.value
    if isinstance(v, dict):
        return [_curve(doc, v, "$", options)]
    if isinstance(v, list) and v and isinstance(v[0], dict):
        return [_curve(doc, c, f"$[{i}]", options) for i, c in enumerate(v)]
    if isinstance(v, np.ndarray | list | Parsed):
        if options.need_tangents:
            fail(doc, "$", 'given tangents need curve objects with "tangents"')
        p = v if isinstance(v, np.ndarray) else positions(doc, v, "$")
        return [Raw(p, "$")]
    fail(doc, "$", f"expected an array of points or a curve object, got {describe(v)}")


def _curve(doc: Doc, obj: object, path: str, options: ReadOptions) -> Raw:
    if not isinstance(obj, dict):
        fail(doc, path, f"expected a curve object, got {describe(obj)}")
    if "points" not in obj:
        kind = obj.get("type")
        if isinstance(kind, str) and kind not in GEOJSON_TYPES:  # GeoJSON, mistyped
            fail(doc, f"{path}.type", f"{quote(kind)} is no GeoJSON type, and a curve object "
                 'has "points"')  # fmt: skip
        fail(doc, path, 'expected a curve object with "points"')
    p = positions(doc, obj["points"], f"{path}.points")
    name, closed = obj.get("name"), obj.get("closed")
    if name is not None and not isinstance(name, str):
        fail(doc, f"{path}.name", f"expected a string, got {describe(name)}")
    if closed is not None and not isinstance(closed, bool):
        fail(doc, f"{path}.closed", f"expected true or false, got {describe(closed)}")
    shape = obj.get("shape")
    if shape is not None and not isinstance(shape, str):
        fail(doc, f"{path}.shape", f"expected a string, got {describe(shape)}")
    t = _per_point_column(doc, obj, "tension", path, len(p))
    b = _per_point_column(doc, obj, "bias", path, len(p))
    m = None
    if options.need_tangents:
        if obj.get("tangents") is None:
            fail(doc, path, 'given tangents need "tangents"')
        m = positions(doc, obj["tangents"], f"{path}.tangents")
        if len(m) != len(p):
            fail(doc, f"{path}.tangents", f"expected {len(p)} tangents, got {len(m)}")
    raw = Raw(p, path, name or None, closed, m, t, b)
    if shape:  # a ring of a shape: closed
        if closed is False:
            fail(doc, f"{path}.closed", 'a ring of a "shape" is closed: drop "closed": false')
        raw.shape, raw.closed = shape, True
    return raw


def _per_point_column(
    doc: Doc, obj: dict[str, object], key: str, path: str, n: int
) -> Array | None:
    """The per-point ``tension`` (>= 0) or ``bias`` (in (-1, 1)), when given."""
    value = obj.get(key)
    if value is None:
        return None
    arr = values(doc, value, f"{path}.{key}", n)
    bad = arr < 0 if key == "tension" else np.abs(arr) >= 1
    if bad.any():
        i = int(np.argmax(bad))
        rule = "tension must be >= 0" if key == "tension" else "bias must be in (-1, 1)"
        item = value[i] if isinstance(value, list) else value
        fail(doc, f"{path}.{key}[{i}]", f"{rule}, got {json.dumps(item)}")
    return arr
