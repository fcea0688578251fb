"""Many curves built at once: one array of segments for a whole set (``build_set``).

Notation: ``m`` curves; ``P`` all input points ``(N, 2)`` one curve after the
other, ``starts`` their offsets ``(m + 1,)``; ``Q`` the kept points, ``K``
the segments of all curves, ``offsets`` ``(m + 1,)``: curve ``j`` owns
segments ``offsets[j]:offsets[j + 1]`` of ``segments`` ``(K, 4, 2)``, as in
shapely's ragged arrays and GeoArrow.

The set is built as one curve would be, over every segment of every curve
at once: the door's passes (finite, in range, repeats and closing duplicates
dropped, distinct points counted) run over ``P`` with curve ids, the
Catmull-Rom tangents (parabola ends) by index arithmetic, and the natural
solve, the bound, the tension and the Hermite step are the one kernel
(:func:`spline.builder.curve.kernel`) with windows that gather each
segment's first and last points.  Each step is the single-curve build's own
arithmetic on the same numbers, so every curve's segments are, bit for bit,
those of :func:`spline.build` of that curve alone (a property test).
Per-curve work is bookkeeping on offsets: no Python loop over curves runs on
the hot path, but the making of the :class:`Curve` views at the end.

Other heuristics, ``ends='paper'``, manual bias, per-point tensions and
anything :func:`spline.build` refuses are built curve by curve (the same
curves, not views of one array; the first refusal names its curve).
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from typing import Any, overload

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import SplineError
from ..points import MAX_COORDINATE, Array, Index, offsets_of
from . import bias as _bias
from .blocks import Tangents
from .curve import (
    DEFAULT_BOUND,
    DEFAULT_TENSION,
    ENDS,
    Curve,
    Drawing,
    _choice,
    build,
    kernel,
)
from .natural import SetSolve
from .tangents import HEURISTICS


@dataclass(eq=False)
class CurveSet:
    """Curves built together: ``segments`` ``(K, 4, 2)`` and ``offsets`` ``(m + 1,)``.

    ``curves[j]`` is curve ``j`` as :func:`spline.build` gives it; built in one
    pass, its arrays are views of the set's (``segments[offsets[j]:offsets[j + 1]]``, ...),
    each curve made on first use.  ``drawing`` holds the build's by-products of
    every segment (:class:`~spline.builder.curve.Drawing`), so that what draws a
    whole set needs no curve of it.
    """

    segments: Array
    offsets: Index
    closed: NDArray[np.bool_]
    curves: Sequence[Curve]
    drawing: Drawing
    dropping: NDArray[np.bool_]
    """``(m,)``: the curves that dropped input points (``curves[j].dropped`` not empty)."""

    def __len__(self) -> int:
        return len(self.curves)


class _Views(Sequence[Curve]):
    """The curves of a set built in one pass, each made on first use and kept.

    Making a curve's views costs about 10 us, more than building its 20
    segments; a command that draws the set from its arrays never pays it."""

    def __init__(self, make: Any, m: int) -> None:
        self._make = make
        self._made: list[Curve | None] = [None] * m

    def __len__(self) -> int:
        return len(self._made)

    @overload
    def __getitem__(self, j: int) -> Curve: ...

    @overload
    def __getitem__(self, j: slice) -> list[Curve]: ...

    def __getitem__(self, j: int | slice) -> Curve | list[Curve]:
        if isinstance(j, slice):
            return [self[i] for i in range(*j.indices(len(self)))]
        made = self._made
        curve = made[j]  # an int, or IndexError as a list says it
        if curve is None:
            curve = made[j] = self._make(j % len(made))
        return curve

    def __iter__(self) -> Iterator[Curve]:
        for j in range(len(self._made)):
            yield self[j]


def _ragged(points: Any, offsets: ArrayLike | None) -> tuple[Array, Index]:
    """All points ``(N, 2)`` and their offsets ``(m + 1,)``, from a list or a ragged array."""
    if offsets is None:
        try:
            parts = [np.asarray(p, dtype=np.float64) for p in points]
        except (TypeError, ValueError) as exc:
            raise SplineError(f"`points` must be arrays of numbers, got {exc}") from None
        for j, p in enumerate(parts):
            if p.ndim != 2 or p.shape[1] != 2:
                if not (p.ndim == 1 and p.size == 0):
                    raise SplineError(f"curve {j}: `points` must have shape (n, 2), got {p.shape}")
        sizes = np.array([len(p) for p in parts], dtype=np.intp)
        flat = np.concatenate([p.reshape(-1, 2) for p in parts]) if parts else np.zeros((0, 2))
        return np.ascontiguousarray(flat), offsets_of(sizes)
    try:
        flat = np.ascontiguousarray(np.asarray(points, dtype=np.float64))
        o = np.asarray(offsets)
    except (TypeError, ValueError) as exc:
        raise SplineError(f"`points` and `offsets` must be arrays of numbers, got {exc}") from None
    if flat.ndim != 2 or flat.shape[1] != 2:
        raise SplineError(f"`points` must have shape (N, 2) with `offsets`, got {flat.shape}")
    if o.ndim != 1 or len(o) < 1 or o[0] != 0 or o[-1] != len(flat) or (np.diff(o) < 0).any():
        raise SplineError("`offsets` must rise from 0 to the number of points")
    return flat, o.astype(np.intp)


def _per_curve(value: Any, m: int, name: str) -> list[Any]:
    """One value per curve: a scalar (or None) for all, or a sequence of ``m``."""
    if value is None or isinstance(value, int | float | np.number | np.bool_):
        return [value] * m
    if isinstance(value, np.ndarray) and value.ndim == 0:
        return [value.item()] * m
    if isinstance(value, Sequence | np.ndarray) and len(value) == m:
        return list(value)
    raise SplineError(f"`{name}` must be one value, or one per curve ({m}), got {value!r:.60}")


def _kept(p: Array, starts: Index, closed: NDArray[np.bool_]) -> tuple[NDArray[np.bool_], Index]:
    """Which input points are kept (repeats and closing duplicates dropped), and how many
    per curve: :func:`spline.points.prepare_points` over the whole set."""
    n = len(p)
    keep = np.ones(n, dtype=bool)
    z = p.view(np.complex128)[:, 0]
    np.not_equal(z[1:], z[:-1], out=keep[1:])
    first = starts[:-1][np.diff(starts) > 0]
    keep[first] = True  # every curve's first point
    m = len(starts) - 1
    cid = np.repeat(np.arange(m), np.diff(starts))
    # the closing duplicate: the last kept point of a closed curve equal to its first
    kept_at = np.flatnonzero(keep)
    last = np.full(m, -1, dtype=np.intp)
    np.maximum.at(last, cid[kept_at], kept_at)
    has = (last >= 0) & closed & (last > starts[:-1])
    j = np.flatnonzero(has)
    same = (p[last[j]] == p[starts[j]]).all(axis=1)
    keep[last[j[same]]] = False
    counts = np.bincount(cid[keep], minlength=m).astype(np.intp)
    return keep, counts


def _catmull_rom(q: Array, o: Index, closed: NDArray[np.bool_]) -> Array:
    """Per kept point, the Catmull-Rom tangent with parabola ends (the single curve's
    :func:`spline.builder.tangents.catmull_rom`, by index arithmetic)."""
    n = len(q)
    m = len(o) - 1
    sizes = np.diff(o)
    cid = np.repeat(np.arange(m), sizes)
    local = np.arange(n) - o[cid]
    size = sizes[cid]
    shut = closed[cid]
    prev = np.where(local == 0, o[cid] + size - 1, np.arange(n) - 1)
    nxt = np.where(local == size - 1, o[cid], np.arange(n) + 1)
    t = np.empty((n, 2))
    np.subtract(q[nxt], q[prev], out=t)
    t *= 0.5
    openc = ~shut
    two = openc & (size == 2)
    ends = openc & ~two & ((local == 0) | (local == size - 1))
    at = np.flatnonzero(ends & (local == 0))  # m_0 = 2 (p_1 - p_0) - m_1
    t[at] = 2.0 * (q[at + 1] - q[at]) - t[at + 1]
    at = np.flatnonzero(ends & (local == size - 1))  # m_-1 = 2 (p_-1 - p_-2) - m_-2
    t[at] = 2.0 * (q[at] - q[at - 1]) - t[at - 1]
    at = np.flatnonzero(two)
    mate = np.where(local[at] == 0, at + 1, at)
    t[at] = q[mate] - q[mate - 1]
    return t


def build_set(
    points: Sequence[ArrayLike] | ArrayLike,
    offsets: ArrayLike | None = None,
    *,
    closed: bool | Sequence[bool] = False,
    tangents: str = "catmull-rom",
    bias: str = "natural",
    tension: Any = None,
    bias_value: Any = 0.0,
    ends: str = "parabola",
    given_tangents: Sequence[ArrayLike] | None = None,
    bound: float | None = DEFAULT_BOUND,
) -> CurveSet:
    """Build every curve of a set at once; curve ``j`` is ``spline.build`` of curve ``j``.

    Parameters
    ----------
    points : sequence of (n_j, 2) array_like, or (N, 2) array_like with ``offsets``
        The curves' points: a list, or all points and their ragged offsets.
    offsets : (m + 1,) array_like, optional
        Curve ``j`` is ``points[offsets[j]:offsets[j + 1]]``.
    closed : bool or sequence of bool
        For every curve, or per curve.
    tension, bias_value, given_tangents : optional
        As for :func:`spline.build`: one value for all curves, or a sequence
        with one per curve (each a scalar or one value per point).
    tangents, bias, ends, bound
        As for :func:`spline.build`, for every curve.

    Raises
    ------
    SplineError
        Naming the first curve that :func:`spline.build` refuses (``curve j: ...``).

    Examples
    --------
    >>> s = build_set([[[0, 0], [1, 1], [2, 0]], [[5, 5], [6, 5], [6, 6], [5, 6]]],
    ...               closed=[False, True])
    >>> s.offsets.tolist(), s.segments.shape
    ([0, 2, 6], (6, 4, 2))
    >>> bool((s.curves[1].segments == build([[5, 5], [6, 5], [6, 6], [5, 6]],
    ...                                      closed=True).segments).all())
    True
    """
    p, starts = _ragged(points, offsets)
    m = len(starts) - 1
    shut = np.array(_per_curve(closed, m, "closed"), dtype=object)
    if not all(isinstance(c, bool | np.bool_) for c in shut):
        raise SplineError(f"`closed` must be a bool or one per curve, got {closed!r}")
    shut = shut.astype(bool)
    heuristic = _choice(tangents, "tangents", HEURISTICS)
    mode = _choice(bias, "bias", _bias.MODES)
    ends = _choice(ends, "ends", ENDS)
    tensions = _per_curve(tension, m, "tension")
    values = _per_curve(bias_value, m, "bias_value")
    given = _per_curve(given_tangents, m, "given_tangents")
    scalars = all(v is None or isinstance(v, int | float | np.number) for v in tensions)
    # what build refuses goes curve by curve, to be refused there: a tension below 0 or not
    # finite, a bias value out of (-1, 1) (checked in every mode), given tangents unasked
    plain = all(v is None or 0.0 <= float(v) < np.inf for v in tensions) if scalars else False
    plain = plain and all(isinstance(v, int | float | np.number) and -1.0 < float(v) < 1.0
                          for v in values) and all(g is None for g in given)  # fmt: skip
    fast = heuristic == "catmull-rom" and ends == "parabola" and mode != "manual" and plain
    low, high = (p.min(initial=0.0), p.max(initial=0.0)) if len(p) else (0.0, 0.0)
    sizes = np.diff(starts)
    if not fast or not (-MAX_COORDINATE <= low and high <= MAX_COORDINATE) or (sizes < 2).any():
        return _one_by_one(p, starts, shut, tensions, values, given, tangents=heuristic,
                           bias=mode, ends=ends, bound=bound)  # fmt: skip
    keep, counts = _kept(p, starts, shut)
    need = np.where(shut, 3, 2)
    if (counts < need).any():
        return _one_by_one(p, starts, shut, tensions, values, given, tangents=heuristic,
                           bias=mode, ends=ends, bound=bound)  # fmt: skip
    bound_value = None if bound is None else _checked_bound(bound)  # checked in every mode
    bound_value = bound_value if mode == "natural" else None
    q = np.ascontiguousarray(p[keep])
    o = offsets_of(counts)
    cid = np.repeat(np.arange(m), counts)
    default = DEFAULT_TENSION[mode]
    per = np.array([default if t is None else float(t) for t in tensions])
    t = per[cid]
    m_pt = _catmull_rom(q, o, shut)
    segs_per = np.where(shut, counts, counts - 1)
    seg_off = offsets_of(segs_per)
    k = int(seg_off[-1])
    seg_cid = np.repeat(np.arange(m), segs_per)
    first_pt = o[seg_cid] + (np.arange(k) - seg_off[seg_cid])
    last_pt = first_pt + 1
    wrap = shut[seg_cid] & (last_pt == o[seg_cid + 1])
    last_pt[wrap] = o[seg_cid[wrap]]
    leaving = np.ascontiguousarray(m_pt[first_pt])
    arriving = np.ascontiguousarray(m_pt[last_pt])

    def first(a: Any, lo: int, hi: int) -> Any:
        return a[first_pt[lo:hi]] if np.ndim(a) else a

    def last(a: Any, lo: int, hi: int) -> Any:
        return a[last_pt[lo:hi]] if np.ndim(a) else a

    b = np.zeros(len(q))
    tg = Tangents(leaving, arriving, first, last)
    segments, drawing = kernel(q, tg, k, mode, t, b, bound_value)
    index_all = np.flatnonzero(keep) - np.repeat(starts[:-1], np.diff(starts))[keep]
    numbers = np.arange(int(counts.max()) if m else 0)  # each curve's `start` is a view of it
    seg_at, pt_at, closed_at = seg_off.tolist(), o.tolist(), shut.tolist()  # ints: fast slices
    size_at = sizes.tolist()
    solve = SetSolve(q, tg, seg_at)  # the natural records of all curves, when one asks

    def curve(j: int) -> Curve:
        lo, hi, plo, phi, size = seg_at[j], seg_at[j + 1], pt_at[j], pt_at[j + 1], size_at[j]
        idx = index_all[plo:phi]
        dropped: tuple[int, ...] = ()
        if phi - plo != size:
            gone = np.ones(size, dtype=bool)
            gone[idx] = False
            dropped = tuple(int(i) for i in np.flatnonzero(gone))
        view = Drawing(drawing.case[lo:hi], drawing.quadratic[lo:hi], drawing.apex[lo:hi],
                       drawing.scale[lo:hi])  # fmt: skip
        start = numbers[: phi - plo] if closed_at[j] else numbers[: phi - plo - 1]
        return Curve.of_set(points=q[plo:phi], index=idx, closed=closed_at[j],
                            segments=segments[lo:hi], start=start, tension=t[plo:phi],
                            mode=mode, heuristic=heuristic, drawing=view, dropped=dropped,
                            ends=ends, given=None, bound=bound_value,
                            _set=(solve, j))  # fmt: skip

    return CurveSet(segments, seg_off, shut, _Views(curve, m), drawing, counts != sizes)


def _checked_bound(bound: object) -> float:
    from ..points import positive

    return positive(bound, "bound")


def _one_by_one(
    p: Array, starts: Index, shut: NDArray[np.bool_], tensions: list[Any], values: list[Any],
    given: list[Any], **kwargs: Any,
) -> CurveSet:  # fmt: skip
    """The set built curve by curve (other heuristics, per-point columns, refusals): the
    same curves, and the first refusal names its curve."""
    curves = []
    for j in range(len(starts) - 1):
        extra: dict[str, Any] = {"bias_value": values[j]}
        if tensions[j] is not None:
            extra["tension"] = tensions[j]
        if given[j] is not None:
            extra["given_tangents"] = given[j]
        try:
            curves.append(build(p[starts[j] : starts[j + 1]], closed=bool(shut[j]), **kwargs,
                                **extra))  # fmt: skip
        except SplineError as exc:
            raise SplineError(f"curve {j}: {exc}") from None
    segments = np.concatenate([c.segments for c in curves]) if curves else np.zeros((0, 4, 2))
    sizes = [len(c.segments) for c in curves]
    offsets = offsets_of(sizes)
    parts = [c.drawing for c in curves]
    drawing = Drawing(*(np.concatenate([getattr(d, f) for d in parts]) if parts else empty
                        for f, empty in _NO_DRAWING.items()))  # fmt: skip
    dropping = np.array([bool(c.dropped) for c in curves], dtype=bool)
    return CurveSet(segments, offsets, shut, curves, drawing, dropping)


_NO_DRAWING = {  # a Drawing's fields, and each one of no segments
    "case": np.zeros(0, dtype=np.int8),
    "quadratic": np.zeros(0, dtype=bool),
    "apex": np.zeros((0, 2)),
    "scale": np.zeros(0),
}
