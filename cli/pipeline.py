"""The one-way pipeline of every command: source bytes -> input curves -> built curves.

Errors of one input are collected, not raised, so that a batch reports every
bad input and still handles the good ones; the command decides what a failure
means for its output.
"""

from __future__ import annotations

import gc
import io
import os
import stat
import sys
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from functools import cached_property
from typing import TYPE_CHECKING, Any, cast

from .names import quote
from .read import read_input
from .read.model import EXTERIOR, INTERIOR, Curves, InputCurve, InputError, check_size
from .requests import CurveOptions

if TYPE_CHECKING:
    import spline
    import spline.relax


@dataclass(eq=False)
class Built:
    """One input curve and the library's curve built from it."""

    source: InputCurve
    curve: spline.Curve
    relaxed: spline.relax.Relaxed | None = None
    """What ``--keep-simple`` did (None without it)."""
    simplified: spline.simplify.Simplified | None = None
    """What ``--simplify`` kept (None without it)."""

    @classmethod
    def of_set(cls, source: InputCurve, done: spline.CurveSet, j: int, box: Any) -> Built:
        """Curve ``j`` of a set built at once, with its box: the curve itself is made on
        first use (:attr:`member`), as drawing a whole set needs none of them."""
        item = object.__new__(cls)
        item.__dict__.update(source=source, relaxed=None, simplified=None, bbox=box,
                             _member=(done, j))  # fmt: skip
        return item

    def __getattr__(self, name: str) -> Any:  # only what __dict__ lacks: a member's curve
        member = self.__dict__.get("_member")
        if name != "curve" or member is None:
            raise AttributeError(name)
        curve = self.__dict__["curve"] = member[0].curves[member[1]]
        return curve

    @property
    def member(self) -> tuple[spline.CurveSet, int] | None:
        """The set the curve was built in and its number there (None: built alone)."""
        member: tuple[spline.CurveSet, int] | None = self.__dict__.get("_member")
        return member

    @property
    def closed(self) -> bool:
        """Whether the curve is closed: from the set for a member, so that asking makes no
        curve."""
        member = self.member
        return bool(member[0].closed[member[1]]) if member else bool(self.curve.closed)

    @property
    def dropping(self) -> bool:
        """Whether the build dropped input points (repeats, a closing duplicate): from the
        set for a member, so that asking makes no curve."""
        member = self.member
        return bool(member[0].dropping[member[1]]) if member else bool(self.curve.dropped)

    @property
    def name(self) -> str:
        return self.source.name

    @cached_property
    def bbox(self) -> Any:
        """The library's exact bounding box, computed once per curve."""
        from spline.analysis.bounds import bbox

        return bbox(self.curve.segments)


def whole_set(built: list[Built]) -> spline.CurveSet | None:
    """The set that ``built`` is, every curve of it in order (:meth:`Built.of_set`); else
    None.  Its arrays are then drawn as they are, and no curve of it is made."""
    member = built[0].member if len(built) > 1 else None
    if member is None:
        return None
    done = member[0]
    if len(done) != len(built):
        return None
    for j, b in enumerate(built):
        m = b.member
        if m is None or m[0] is not done or m[1] != j:
            return None
    return done


def shown(source: str) -> str:
    """The name of a source in messages."""
    return "<stdin>" if source == "-" else source


CHUNK = 1 << 20  # bytes per read of a stream
COUNT_PAST = 64 << 20  # bytes read past the limit, and dropped, to say how large a stream was


def read_bytes(source: str, hint: bool = False) -> bytes:
    """The whole input, at most the size limit: from a file, a device, a FIFO or stdin.

    A regular file's size is known before reading; anything else (a pipe,
    ``/dev/zero``, ``<(...)``, ``/proc`` files) is read a chunk at a time and
    refused once past the limit, so that memory never grows beyond it.  With
    ``hint``, a terminal on stdin gets one line saying what it waits for.
    """
    if source == "-":
        if sys.stdin.isatty():  # points typed at the terminal: no progress line over them
            from . import progress

            if hint:
                from .errors import say

                say("reading points from stdin; Ctrl-D to end")
            with progress.held():
                return _bounded(cast(io.BufferedIOBase, sys.stdin.buffer), shown(source))
        return _bounded(cast(io.BufferedIOBase, sys.stdin.buffer), shown(source))
    try:
        with open(source, "rb") as handle:
            size = os.fstat(handle.fileno())
            if not stat.S_ISREG(size.st_mode):
                return _bounded(handle, source)
            check_size(source, size.st_size)  # before reading a byte
            data = handle.read(size.st_size + 1)  # one read: no copy of a large file
            if len(data) <= size.st_size:
                return data
            return _bounded(handle, source, data)  # it grew while being read
    except OSError as exc:
        reason = exc.strerror or type(exc).__name__
        raise InputError(source, None, f"cannot read: {reason}") from None


def _bounded(stream: io.BufferedIOBase, where: str, head: bytes = b"") -> bytes:
    """Read ``stream`` to its end after ``head``, refusing it (one line) past the limit."""
    import cli.read.model as limits  # the limit is read here, when reading: tests lower it

    limit = limits.MAX_INPUT_BYTES
    chunks: list[bytes] = [head] if head else []
    total = len(head)
    while total <= limit:
        chunk = stream.read1(min(CHUNK, limit + 1 - total))  # one read: a tty ends at Ctrl-D
        if not chunk:
            return b"".join(chunks)
        chunks.append(chunk)
        total += len(chunk)
    chunks.clear()  # too large: what was read goes now; the rest is only counted
    while total <= limit + COUNT_PAST:
        chunk = stream.read1(CHUNK)
        if not chunk:
            check_size(where, total)
        total += len(chunk)
    raise InputError(
        where, None, f"over {limit + COUNT_PAST} bytes, more than the limit of {limit} (1 GiB)"
    )


def _build_kwargs(item: InputCurve, options: CurveOptions) -> dict[str, Any]:
    """The :func:`spline.build` keywords of one input curve (but its points)."""
    kwargs: dict[str, Any] = {
        "closed": item.closed,
        "tangents": options.tangents,
        "bias": options.bias,
        "tension": options.tension if item.tension is None else item.tension,
        "ends": options.ends,
    }
    if options.bias == "manual":
        kwargs["bias_value"] = options.bias_value if item.bias is None else item.bias
    if options.tangents == "given":
        kwargs["given_tangents"] = item.tangents
    if options.bound is not None and options.bias == "natural":
        kwargs["bound"] = None if options.bound == "none" else options.bound
    return kwargs


def build_curve(item: InputCurve, options: CurveOptions) -> Built:
    """Call the library; its errors become input errors naming the curve."""
    import spline

    from .errors import user_terms

    kwargs = _build_kwargs(item, options)

    try:
        if options.simplify is not None:
            from spline.simplify import simplify

            from .write.rounding import fitted

            found = simplify(
                item.points, fitted(options.simplify), keep_simple=options.keep_simple, **kwargs
            )
            if found.relaxed is not None:
                _warn_not_simple(item, found.relaxed, options.warn)
            return _in_range(Built(item, found.curve, found.relaxed, found))
        if not options.keep_simple:
            return _in_range(Built(item, spline.build(item.points, **kwargs)))
        from spline.relax import keep_simple

        relaxed = keep_simple(item.points, **kwargs)
    except spline.SplineError as exc:
        message = f"curve {quote(item.name)}: {user_terms(str(exc))}"
        raise InputError(item.source, item.place, message) from None
    _warn_not_simple(item, relaxed, options.warn)
    return _in_range(Built(item, relaxed.curve, relaxed))


def _warn_not_simple(item: InputCurve, relaxed: Any, warn: bool) -> None:
    from .errors import say

    if warn and not relaxed.polygon_simple:
        what = "polygon" if item.closed else "polyline"
        say(
            f"warning: {item.source}: curve {quote(item.name)}: the input {what} is not "
            "simple; --keep-simple does nothing"
        )


LARGEST = 1e300  # control points beyond this overflow the analyses' products


def _in_range(built: Built) -> Built:
    """Refuse a curve whose control points overflow (a huge tension, say), naming it."""
    seg = built.curve.segments
    if not (-LARGEST <= seg.min() and seg.max() <= LARGEST):  # NaN fails too
        item = built.source
        raise InputError(
            item.source,
            item.place,
            f"curve {quote(item.name)}: its control points reach beyond ±1e300 "
            "(a tension too large for these coordinates?)",
        )
    return built


class Input(list[Built]):
    """One input's built curves, in input order, and what :class:`~cli.read.model.Curves`
    says of its structure: ``features`` (GeoJSON; else None), ``by_raw`` and ``members``."""

    def __init__(self, built: list[Built], read: Curves) -> None:
        super().__init__(built)
        self.features = read.features
        self.by_raw = read.by_raw
        self.members = read.members


def curves_of(source: str, options: CurveOptions) -> Input:
    """Every curve of one input, built; raises InputError for the first problem.

    In a collection (several curves) a curve that cannot be read or built is
    left out with one warning line, unless ``--strict``; when none is left,
    the first problem is the input's error.  A polygon whose exterior ring is
    left out goes with its holes.
    """
    data = read_bytes(source, hint=options.warn)
    with _made_at_once(len(data) >= _LARGE_INPUT):
        items = read_input(shown(source), data, options.read)
        if options.simplify is not None or options.keep_simple:
            from . import progress

            progress.now(_doing(source, options, read=True))  # reading is done
        left_out = list(items.left_out)
        several = sum(c.role != INTERIOR for c in items) + len(left_out) > 1
        several = several and not options.read.strict
        together = _built_together(items, options)
    slots: list[Built | None] = [None] * len(items) if together is None else list(together)
    if together is not None and options.keep_simple:
        slots = _settled(together, options)
    failed: set[tuple[int, int]] = set()  # (unit, part) whose exterior ring is left out
    for k, item in enumerate(items):
        if slots[k] is not None:
            continue
        try:
            slots[k] = build_curve(item, options)
        except InputError as exc:
            if not several:
                raise
            left_out.append(exc.with_traceback(None))  # kept: not its frames (a cycle)
            if item.role == EXTERIOR:
                failed.add((id(item.unit), item.part))
    built = [b for b in slots if b is not None]
    if failed:
        built = [b for b in built if (id(b.source.unit), b.source.part) not in failed]
    if not built:
        raise left_out[0]
    if options.keep_simple and len(built) > 1:
        built = _kept_apart(built, options)
    if options.warn:
        from .errors import say

        for problem in left_out:
            say(f"warning: {_left_out(problem)}")
    return Input(built, items)


_LARGE_INPUT = 1 << 20  # bytes: an input this large pauses the collector while it is made


@contextmanager
def _made_at_once(large: bool) -> Iterator[None]:
    """Python's cycle collector paused while an input's objects are made, and those
    objects then left out of its later passes (:func:`gc.freeze`).

    A collection of 10,000 features makes about a million objects (the parsed
    document, a curve and its views per feature), none of them in a cycle, so
    every pass of the collector over them is wasted: about 0.3 s of the 1.6 s
    of ``path`` on 10,000 LineStrings.  Frozen objects are still freed when the
    last reference goes (reference counting); only a cycle among them would
    outlive its input, and reading and building make none (a test).  What is
    already garbage is collected first, while the collector has little to look
    at (what an earlier input made is frozen): a cycle left by other code (a run
    before, in one process) is not frozen with it (a test).  A small input
    (below :data:`_LARGE_INPUT`) is made as any code is: that first collection
    would cost more than the collector's passes over it."""
    if not large:
        yield
        return
    was = gc.isenabled()
    gc.collect()
    gc.disable()
    try:
        yield
    finally:
        gc.freeze()
        if was:
            gc.enable()


def _built_together(items: list[InputCurve], options: CurveOptions) -> list[Built] | None:
    """Every curve of a collection built as one set (:func:`spline.build_set`, the same
    curves as one by one), with their boxes; None when a curve is refused (then each is
    built alone, so that each refusal names its curve) or for ``--simplify``, which works
    curve by curve."""
    if len(items) < 2 or options.simplify is not None:
        return None
    import numpy as np

    import spline
    from spline.analysis.bounds import bboxes

    each = [_build_kwargs(item, options) for item in items]
    common = {k: v for k, v in each[0].items() if k not in _PER_CURVE}
    per: dict[str, Any] = {
        k: [kw.get(k) for kw in each] for k in _PER_CURVE if any(k in kw for kw in each)
    }
    try:
        done = spline.build_set([item.points for item in items], **common, **per)
    except spline.SplineError:
        return None
    seg = done.segments
    if not (-LARGEST <= seg.min() and seg.max() <= LARGEST):  # NaN too: curve by curve
        return None
    boxes = np.ascontiguousarray(bboxes(seg, done.offsets))
    return [
        Built.of_set(item, done, j, box)
        for j, (item, box) in enumerate(zip(items, boxes, strict=True))
    ]


_PER_CURVE = ("closed", "tension", "bias_value", "given_tangents")


def _settled(built: list[Built], options: CurveOptions) -> list[Built | None]:
    """``--keep-simple`` on a collection built as one set: the curves with nothing to relax
    (:func:`spline.relax.settled`, over the whole set at once) keep their build; the
    others are None, to be relaxed one by one (:func:`build_curve`)."""
    from spline.relax import settled

    out: list[Built | None] = []
    for b, relaxed in zip(built, settled([b.curve for b in built]), strict=True):
        if relaxed is not None:
            b.relaxed = relaxed
            _warn_not_simple(b.source, relaxed, options.warn)
        out.append(b if relaxed is not None else None)
    return out


def _kept_apart(built: list[Built], options: CurveOptions) -> list[Built]:
    """``--keep-simple`` on the set (:func:`spline.apart.keep_apart`): curves whose inputs
    keep apart keep apart.  A simplified curve is an obstacle, not relaxed."""
    from . import progress

    progress.now("keeping the curves apart")
    import spline
    from spline.apart import keep_apart

    from .errors import user_terms

    per_curve = []
    for b in built:
        kwargs = _build_kwargs(b.source, options)
        kwargs.pop("closed")
        per_curve.append(kwargs)
    if all(b.simplified is not None for b in built):  # --simplify: points go back too
        return _simplified_apart(built, per_curve)
    fixed = [b.simplified is not None or b.relaxed is None for b in built]
    relaxed = [b.relaxed for b in built]
    try:
        done = keep_apart(
            [
                b.source.points if not f else b.curve.points
                for b, f in zip(built, fixed, strict=True)
            ],
            closed=[b.curve.closed for b in built],
            per_curve=per_curve,
            relaxed=relaxed,  # type: ignore[arg-type]
            fixed=fixed,
        )
    except spline.SplineError as exc:
        first = built[0].source
        raise InputError(first.source, None, user_terms(str(exc))) from None
    out = []
    for b, r, f in zip(built, done, fixed, strict=True):
        out.append(b if f or r is b.relaxed else _in_range(Built(b.source, r.curve, r)))
    return out


def _simplified_apart(built: list[Built], per_curve: list[dict[str, Any]]) -> list[Built]:
    """``--keep-simple`` on a set of ``--simplify``d curves
    (:func:`spline.simplify.together.simplified_apart`): the set keeps its inputs'
    arrangement, with points put back where the kept points' polylines do not, and every
    input point stays within the tolerance."""
    import spline
    from spline.simplify.together import simplified_apart

    from .errors import user_terms

    found = [b.simplified for b in built if b.simplified is not None]
    inputs = [b.source.points for b in built]
    closed = [b.curve.closed for b in built]
    try:
        done = simplified_apart(inputs, found, closed=closed, per_curve=per_curve)
    except spline.SplineError as exc:
        first = built[0].source
        raise InputError(first.source, None, user_terms(str(exc))) from None
    return [b if s is f else _in_range(Built(b.source, s.curve, s.relaxed, s))
            for b, s, f in zip(built, done, found, strict=True)]  # fmt: skip


def _left_out(problem: InputError) -> str:
    """The warning of a curve left out: its error's own line (file, place, message), and
    what became of it (a geometry with no curve, such as a Point, is not left out of what
    ``sample --format geojson|wkt`` writes: it has nothing to draw)."""
    became = "nothing to draw" if problem.absent else "left out"
    return f"{problem}; {became} (--strict makes it an error)"


def _doing(source: str, options: CurveOptions, read: bool = False) -> str:
    """The progress line's label for an input: its steps, from reading (or, once ``read``,
    from what follows it)."""
    steps = [] if read else ["reading"]
    if options.simplify is not None:
        steps.append("simplifying")
    if options.keep_simple:
        steps.append("keeping it simple")
    return f"{shown(source)}: {', '.join(steps)}"


def each_input(
    sources: list[str], options: CurveOptions, errors: list[str]
) -> Iterator[tuple[str, Input]]:
    """(source, curves) per good input; each bad input's message goes to ``errors``."""
    from . import progress

    for source in sources:
        progress.now(_doing(source, options))
        try:
            yield source, curves_of(source, options)
        except InputError as exc:
            errors.append(str(exc))
