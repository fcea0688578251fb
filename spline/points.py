"""The door: validate and normalise points, per-point arrays and segments, once.

Notation: ``p`` points ``(n, 2)``, ``t`` tension.  Everything after this module
trusts its input: finite float64 arrays of the right shapes.

Decisions (documented in the README):

* A closed curve given with its closing duplicate (last point equal to the
  first) loses that duplicate.
* Repeated consecutive points (exactly equal, wrap-around included for closed
  curves) are dropped and reported in ``index`` / ``dropped``: a zero-length
  chord has no direction and would give NaN (the classic d3-shape #20 bug).
  Per-point values of a dropped point are those of the first copy kept.
"""

from __future__ import annotations

from dataclasses import dataclass
from numbers import Real

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .errors import SplineError
from .parallel import concurrently

Array = NDArray[np.float64]
Index = NDArray[np.intp]

#: Coordinates (and given tangents) must be within +-MAX_COORDINATE: the report
#: squares cross products of coordinates, which overflows near 1e77.
MAX_COORDINATE = 1e75
_PARALLEL = 1 << 17  # points from which the door's passes run in threads


@dataclass(eq=False)
class Prepared:
    """Validated points: ``p`` the kept points, ``index`` their input indices."""

    p: Array
    index: NDArray[np.intp]
    n_input: int


def _float_array(value: ArrayLike, name: str) -> Array:
    try:
        arr = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise SplineError(f"`{name}` must be an array of numbers, got {_short(value)}") from exc
    return arr


def _short(value: object) -> str:
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def _check_finite(arr: Array, name: str) -> None:
    bad = ~np.isfinite(arr)
    if bad.any():
        where = np.argwhere(bad)[0]
        at = tuple(int(i) for i in where)
        place = f" at point {at[0]}" if at else ""
        raise SplineError(f"`{name}` must be finite, got {float(arr[at])!r}{place}")


def _check_range(arr: Array, name: str) -> None:
    big = np.abs(arr) > MAX_COORDINATE
    if big.any():
        at = int(np.argwhere(big)[0][0])
        value = float(arr[tuple(np.argwhere(big)[0])])
        raise SplineError(
            f"`{name}` must be within +-{MAX_COORDINATE:g}, got {value!r} at point {at}"
        )


def offsets_of(sizes: ArrayLike) -> NDArray[np.intp]:
    """Ragged offsets ``(m + 1,)`` of ``sizes``: part ``j`` is ``offsets[j]:offsets[j + 1]``.

    >>> offsets_of([3, 0, 2]).tolist()
    [0, 3, 3, 5]
    """
    out: NDArray[np.intp] = np.zeros(len(np.asarray(sizes)) + 1, dtype=np.intp)
    np.cumsum(sizes, out=out[1:])
    return out


def positive(value: object, name: str) -> float:
    """``value`` as a finite float > 0 (a real number, not a bool), else SplineError.

    >>> positive(2, "bound")
    2.0
    """
    ok = isinstance(value, Real) and not isinstance(value, bool | np.bool_)
    number = float(value) if ok else np.nan  # type: ignore[arg-type]
    if not 0.0 < number < np.inf:
        raise SplineError(f"`{name}` must be a finite number > 0, got {value!r}")
    return number


def prepare_points(points: ArrayLike, closed: bool) -> Prepared:
    """Validate ``points`` ``(n, 2)``; drop the closing and repeated points."""
    p = _float_array(points, "points")
    if p.ndim != 2 or p.shape[1] != 2:
        if p.ndim == 1 and p.size == 0:
            p = p.reshape(0, 2)
        else:
            raise SplineError(f"`points` must have shape (n, 2), got shape {p.shape}")
    n_input = len(p)
    keep = np.empty(n_input, dtype=bool)

    def distinct() -> None:
        if n_input:
            keep[0] = True
        # a point as one complex number: one comparison per point (-0.0 == 0.0 still)
        z = np.ascontiguousarray(p).view(np.complex128)[:, 0]
        np.not_equal(z[1:], z[:-1], out=keep[1:])

    # independent passes over the points, side by side on large inputs; the
    # copy is made in case nothing is dropped (the curve must not alias the input)
    big = n_input >= _PARALLEL
    low, high, copy, _ = concurrently(
        [lambda: p.min(initial=0.0), lambda: p.max(initial=0.0), p.copy, distinct], worth=big
    )
    # NaN fails both comparisons
    if not (-MAX_COORDINATE <= low and high <= MAX_COORDINATE):
        _check_finite(p, "points")
        _check_range(p, "points")
    if n_input < 2:
        raise SplineError(f"`points` needs at least 2 points, got {n_input}")
    index = np.arange(n_input) if keep.all() else np.flatnonzero(keep)
    # the closing duplicate: kept neighbours differ, so the trailing run of
    # copies of P_0 has at most one kept point, the last
    if closed and len(index) > 1 and (p[index[-1]] == p[0]).all():
        index = index[:-1]
    need = 3 if closed else 2
    if len(index) < need:
        kind = "a closed curve" if closed else "an open curve"
        raise SplineError(
            f"`points` needs at least {need} distinct points for {kind}, got {len(index)}"
        )
    used = copy if len(index) == n_input else p[index]
    return Prepared(p=np.ascontiguousarray(used), index=index, n_input=n_input)


def per_point(value: ArrayLike, name: str, prep: Prepared) -> Array:
    """A scalar or one value per input point, taken at the kept points: ``(n,)``."""
    arr = _float_array(value, name)
    n = len(prep.index)
    if arr.ndim == 0:
        _check_finite(arr, name)
        return np.full(n, float(arr))
    if arr.ndim != 1 or len(arr) not in (prep.n_input, n):
        raise SplineError(
            f"`{name}` must be a number or have one value per point ({prep.n_input}), "
            f"got shape {arr.shape}"
        )
    _check_finite(arr, name)
    return arr[prep.index] if len(arr) == prep.n_input else arr


def per_point_vectors(value: ArrayLike, name: str, prep: Prepared) -> Array:
    """One 2-vector per input point, taken at the kept points: ``(n, 2)``."""
    arr = _float_array(value, name)
    if arr.ndim != 2 or arr.shape[1] != 2 or len(arr) not in (prep.n_input, len(prep.index)):
        raise SplineError(f"`{name}` must have shape ({prep.n_input}, 2), got shape {arr.shape}")
    _check_finite(arr, name)
    _check_range(arr, name)
    return arr[prep.index] if len(arr) == prep.n_input else arr


HUGE = 1e300  # segment coordinates beyond this could overflow the differences


def segments_array(segments: ArrayLike) -> Array:
    """The shape half of the door: contiguous float64 ``(k, 4, 2)``, ``k >= 1``.

    >>> segments_array([[[0, 0], [1, 0], [2, 0], [3, 0]]]).shape
    (1, 4, 2)
    """
    try:
        p = np.asarray(segments, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        text = repr(segments)[:60]
        raise SplineError(f"`segments` must be an array of numbers, got {text}") from exc
    if p.ndim != 3 or p.shape[1:] != (4, 2) or len(p) == 0:
        raise SplineError(f"`segments` must have shape (k, 4, 2) with k >= 1, got {p.shape}")
    return np.ascontiguousarray(p)


def checked_segments(segments: ArrayLike) -> Array:
    """The door for segments: finite float64 ``(k, 4, 2)``, ``k >= 1``, ``|x| <= 1e300``.

    >>> checked_segments([[[0, 0], [1, 0], [2, 0], [3, 0]]]).shape
    (1, 4, 2)
    """
    p = segments_array(segments)
    if not (-HUGE <= p.min() and p.max() <= HUGE):  # NaN fails too
        at = tuple(int(i) for i in np.argwhere(~(np.abs(p) <= HUGE))[0])
        raise SplineError(f"`segments` must be finite and <= {HUGE:g}, got {p[at]!r} at {at}")
    return p


def checked_curve(segments: ArrayLike) -> Array:
    """The door for polylines: valid segments where segment ``i`` ends at ``i + 1``'s start.

    Ends may differ by rounding (``1e-12`` of the largest end coordinate); the
    polyline then uses the next segment's start.

    >>> checked_curve([[[0, 0], [1, 0], [2, 0], [3, 0]], [[3, 0], [4, 0], [5, 0], [6, 0]]]).shape
    (2, 4, 2)
    """
    p = checked_segments(segments)
    start, end = p[1:, 0], p[:-1, 3]
    if np.array_equal(start, end):  # built curves join exactly: one pass, no temporaries
        return p
    jump = np.abs(start - end)
    if len(jump) and jump.max() > 1e-12 * max(float(np.abs(end).max()), 1e-300):
        i = int(np.argmax(jump.max(axis=1)))
        raise SplineError(
            f"`segments` must join up (segment i ends where i + 1 starts), "
            f"got a gap of {float(np.hypot(*jump[i]))!r} after segment {i}"
        )
    return p
