"""What a command is asked to do, typed: built once from click's values (:mod:`cli.options`).

The commands, the pipeline and the writers receive these, never click's
dictionary of options.  Values are as given (checked by click's types); what
needs more checking (colours, lengths, ``--show``, ``--compare``, the choice
of sampling) is checked by the module that uses it, at the moment the command
has always checked it, so that the first problem reported stays the same.
Requests are plain dataclasses, not frozen ones: a frozen class costs a
millisecond of start-up each (its generated methods), and nothing writes to a
request after :func:`cli.options.request_of` has built it.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from .read.model import ReadOptions


@dataclass(eq=False)
class CurveOptions:
    """The library's keywords, as given on the command line."""

    tangents: str = "catmull-rom"
    bias: str = "natural"
    tension: float | None = None
    bias_value: float = 0.0
    ends: str = "parabola"
    bound: float | str | None = None
    """A number, ``"none"`` (unbounded), or None: the library's default."""
    simplify: float | None = None
    """``--simplify``'s tolerance (None: every point is kept)."""
    read: ReadOptions = field(default_factory=ReadOptions)
    keep_simple: bool = False
    warn: bool = True


@dataclass(eq=False, kw_only=True)
class Request:
    """Every command: the curves, ``-o``, ``-q``, ``--precision`` (None: the default rule)."""

    curve: CurveOptions
    output: str
    quiet: bool
    precision: int | None = None


@dataclass(eq=False, kw_only=True)
class PathRequest(Request):
    """``path``: also ``--y-down``."""

    y_down: bool


@dataclass(eq=False, kw_only=True)
class SvgRequest(PathRequest):
    """``svg``: also the folder, the drawing's options as typed, overlays and comparison."""

    out_dir: str | None
    stroke: str | None
    fill: str | None
    stroke_width: str | None
    width: str | None
    height: str | None
    show: str
    compare: str | None


@dataclass(eq=False, kw_only=True)
class SampleRequest(Request):
    """``sample``: the sampling as given (at most one of three), the format, extra columns."""

    per_segment: int | None
    spacing: float | None
    tolerance: float | None
    fmt: str
    columns: str


@dataclass(eq=False, kw_only=True)
class CheckRequest(Request):
    """``check``: the format and ``--require``."""

    fmt: str
    require: tuple[str, ...]
