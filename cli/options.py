"""The options shared by the commands, with the library's words and defaults.

Every default a user can get is stated in ``--help``.  Paths (inputs, ``-o``,
``--out-dir``) are of type :class:`PathText`: shell completion offers file
names, and the value reaches the command as typed, so that missing or
unreadable files get the one-line messages of the readers and writers.
"""

from __future__ import annotations

import dataclasses
import math
import re
from collections.abc import Callable
from typing import TYPE_CHECKING, Any, TypeVar

import click
from click.shell_completion import CompletionItem

if TYPE_CHECKING:
    from .requests import Request

F = TypeVar("F", bound=Callable[..., Any])
R = TypeVar("R", bound="Request")

TANGENTS = ["catmull-rom", "centripetal", "chordal", "bisector", "given"]
BIASES = ["natural", "none", "manual"]


def _stack(*decorators: Callable[[F], F]) -> Callable[[F], F]:
    def apply(func: F) -> F:
        for decorator in reversed(decorators):
            func = decorator(func)
        return func

    return apply


class PathText(click.types.StringParamType):
    """A file (or, with ``kind="dir"``, a folder) name: completed by the shell, not checked.

    A string type (whose base is the same in every click release we support),
    not ``click.Path``: the readers and writers give missing, unreadable or
    misplaced files their one-line messages.
    """

    name = "path"

    def __init__(self, kind: str = "file") -> None:
        self.kind = kind

    def shell_complete(
        self, ctx: click.Context, param: click.Parameter, incomplete: str
    ) -> list[CompletionItem]:
        # the shell completes names of this kind itself (click's bash, zsh and fish scripts)
        return [CompletionItem(incomplete, type=self.kind)]


def _positive(text: str) -> float | None:
    """``text`` as a finite number > 0, else None."""
    try:
        number = float(text)
    except ValueError:
        return None
    return number if 0.0 < number < float("inf") else None


class Positive(click.types.StringParamType):
    """A finite number > 0 (``--simplify``)."""

    name = "float"
    words: tuple[str, ...] = ()  # words taken as they are
    wanted = "a finite number > 0"

    def convert(self, value: Any, param: click.Parameter | None, ctx: click.Context | None) -> Any:
        if isinstance(value, float):
            return value
        text = str(value).strip()
        if text.lower() in self.words:
            return text.lower()
        number = _positive(text)
        if number is None:
            self.fail(f"{text[:40]!r} is not {self.wanted}", param, ctx)
        return number


class FiniteRange(click.FloatRange):
    """click's ``FloatRange`` that refuses NaN and the infinities (NaN passes every range
    test, as no comparison with it is true): ``--tension nan`` is one usage line, not an
    error per input."""

    def convert(self, value: Any, param: click.Parameter | None, ctx: click.Context | None) -> Any:
        number = super().convert(value, param, ctx)
        if not math.isfinite(number):
            self.fail(f"{str(value)[:40]!r} is not a finite number", param, ctx)
        return number


class Bound(Positive):
    """``--bound``: a finite number > 0, or ``none`` (the paper's unbounded rule)."""

    name = "bound"
    words = ("none",)
    wanted = "a number > 0 or none"


class OneLineUsage(click.UsageError):
    """A usage error said as every error is: one line, ``cardinal: <option>: <what>``."""

    def __init__(self, error: click.UsageError, ctx: click.Context | None = None) -> None:
        super().__init__(error.message, error.ctx)  # exit code 2, as every usage error
        self.line = _usage_line(error, ctx or error.ctx)

    def show(self, file: Any = None) -> None:
        from .errors import say

        say(self.line)


def _usage_line(error: click.UsageError, ctx: click.Context | None) -> str:
    """``--tension: 'abc' is not a valid float``; ``no such option: --colour``; ..."""
    if isinstance(error, click.BadParameter) and error.param is not None:
        where = error.param.opts[0] if error.param.opts else error.param.name
        if isinstance(error.param, click.Argument):
            where = (error.param.metavar or str(error.param.name)).strip("[].")
        text = f"{where}: {_short(error.message)}"
    else:
        text = error.format_message()
        text = text[:1].lower() + text[1:]
    for click_words, ours in _WORDS:
        text = text.replace(click_words, ours)
    command = ctx.command_path if ctx is not None else "cardinal"
    return f"{text.rstrip('.')} (see {command} --help)"


# click's words for its types, in the words of this tool's help
_WORDS = (
    ("is not a valid float range", "is not a number"),
    ("is not a valid float", "is not a number"),
    ("is not a valid integer range", "is not a whole number"),
    ("is not a valid integer", "is not a whole number"),
    (". Did you mean", "; did you mean"),
)


def _short(message: str) -> str:
    """click quotes the whole value it refuses: at most 40 characters of it here."""
    return re.sub(r"'([^']{40})[^']+'", r"'\1...'", message)


class Command(click.Command):
    """A command whose usage errors are one line (:class:`OneLineUsage`)."""

    def parse_args(self, ctx: click.Context, args: list[str]) -> list[str]:
        try:
            return super().parse_args(ctx, args)
        except click.exceptions.NoArgsIsHelpError:
            raise
        except click.UsageError as error:
            raise OneLineUsage(error, ctx) from None


class Group(click.Group):
    """The group: its own usage errors (an unknown command) are one line too."""

    command_class = Command

    def parse_args(self, ctx: click.Context, args: list[str]) -> list[str]:
        try:
            return super().parse_args(ctx, args)
        except click.exceptions.NoArgsIsHelpError:
            raise
        except click.UsageError as error:
            raise OneLineUsage(error) from None

    def resolve_command(
        self, ctx: click.Context, args: list[str]
    ) -> tuple[str | None, click.Command | None, list[str]]:
        try:
            return super().resolve_command(ctx, args)
        except click.UsageError as error:
            raise OneLineUsage(error) from None


def resolve_bias(opts: dict[str, Any]) -> None:
    """``--bias-value`` implies ``--bias manual``; with another ``--bias`` it is a usage error.

    The exception is ``--compare manual``, which draws the comparison with that
    bias value: then the main curve keeps the default (natural) bias.  Fills in
    the defaults (natural, 0).
    """
    value, bias = opts.get("bias_value"), opts.get("bias")
    compare_manual = (opts.get("compare") or "").strip() == "manual"
    if value is None:
        opts["bias"], opts["bias_value"] = bias or "natural", 0.0
    elif bias is None:
        opts["bias"] = "natural" if compare_manual else "manual"
    elif bias != "manual" and not compare_manual:
        from .errors import UsageProblem

        raise UsageProblem(
            f"--bias-value {value:g} has no effect with --bias {bias}; "
            "use --bias manual (or leave --bias out)"
        )


def refuse_idle_bound(opts: dict[str, Any]) -> None:
    """``--bound`` bounds natural bias only: with ``--bias none`` or ``manual`` it is idle.

    The exception is ``--compare natural``, whose curves it bounds.
    """
    bound, bias = opts.get("bound"), opts.get("bias")
    compare = (opts.get("compare") or "").strip()
    drawn_by_compare = compare and compare not in ("none", "manual") and "=" not in compare
    if bound is None or bias == "natural" or drawn_by_compare:
        return  # (a --compare that is not a setting gets its own message later)
    from .errors import UsageProblem

    shown = "none" if bound == "none" else f"{bound:g}"
    raise UsageProblem(
        f"--bound {shown} has no effect with --bias {bias} (it bounds natural bias only; "
        "manual's magnitudes are within 2 t chords by construction, none's are set by the "
        "neighbouring chords)"
    )


def refuse_idle_ends(opts: dict[str, Any]) -> None:
    """``--ends paper`` with ``--closed``: closed curves have no ends, the option is idle."""
    from .errors import UsageProblem

    if opts.get("closed") is True and opts.get("ends") == "paper":
        raise UsageProblem("--ends paper has no effect with --closed (closed curves have no ends)")
    if opts.get("simplify") is not None and opts.get("ends") == "paper":
        raise UsageProblem(
            "--simplify needs --ends parabola (with paper ends the curve misses the end points)"
        )


def request_of(kind: type[R], opts: dict[str, Any], quiet: bool) -> R:
    """The typed request ``kind`` from click's values, once the refusals above have run.

    Every field of ``kind`` is the option of the same name; the curve's part
    (the library's keywords and the reading options) is :class:`CurveOptions`.
    """
    from .read.model import ReadOptions
    from .requests import CurveOptions

    read = ReadOptions(
        input_format=opts["input_format"],
        x=opts["x_column"],
        y=opts["y_column"],
        closed=opts["closed"],
        need_tangents=opts["tangents"] == "given",
        strict=opts.get("strict", False),
    )
    curve = CurveOptions(
        tangents=opts["tangents"],
        bias=opts["bias"],
        tension=opts["tension"],
        bias_value=opts["bias_value"],
        ends=opts["ends"],
        bound=opts.get("bound"),
        simplify=opts.get("simplify"),
        read=read,
        keep_simple=opts.get("keep_simple", False),
        warn=not quiet,
    )
    given = {f.name for f in dataclasses.fields(kind)} - {"curve", "quiet"}
    return kind(curve=curve, quiet=quiet, **{name: opts[name] for name in given if name in opts})


def inputs_argument(func: F) -> F:
    """INPUT...: files, or ``-`` for stdin (the default)."""
    return click.argument("inputs", nargs=-1, metavar="[INPUT]...", type=PathText())(func)


curve_options = _stack(
    click.option(
        "--tangents",
        type=click.Choice(TANGENTS),
        default="catmull-rom",
        show_default=True,
        help="Tangent directions.",
    ),
    click.option(
        "--bias",
        type=click.Choice(BIASES),
        default=None,
        show_default="natural; manual with --bias-value",
        help="Tangent magnitudes.",
    ),
    click.option(
        "--bias-value",
        type=FiniteRange(-1, 1, min_open=True, max_open=True),
        default=None,
        show_default="0; a bias column wins",
        metavar="B",
        help="b in (-1, 1) for --bias manual (implies it).",
    ),
    click.option(
        "--tension",
        type=FiniteRange(min=0),
        default=None,
        show_default="2 for natural, 1 for none and manual; a tension column wins",
        metavar="T",
        help="t >= 0; 0 is the control polygon.",
    ),
    click.option(
        "--bound",
        type=Bound(),
        default=None,
        show_default="2",
        metavar="B|none",
        help="Natural bias: scale a segment's tangents down to at most B chords "
        "(none: the paper's unbounded rule).",
    ),
    click.option(
        "--simplify",
        type=Positive(),
        default=None,
        show_default="off",
        metavar="TOL",
        help="Keep only the points needed for every input point to lie within TOL of the curve.",
    ),
    click.option(
        "--closed/--open",
        default=None,
        show_default="what the input says",
        help='Close the curve or leave it open (input: a Polygon, "closed", last point = first).',
    ),
    click.option(
        "--ends",
        type=click.Choice(["parabola", "paper"]),
        default="parabola",
        show_default=True,
        help="End rule of open curves (paper: the end points only shape the end tangents).",
    ),
    click.option(
        "--keep-simple",
        is_flag=True,
        help="Lower the tension where the curve crosses itself (a simple input stays simple).",
    ),
    click.option(
        "--strict",
        is_flag=True,
        help="Fail on a curve of a collection that cannot be built (default: leave it out, "
        "with a warning).",
    ),
    click.option(
        "--input-format",
        type=click.Choice(["auto", "csv", "json", "geojson"]),
        default="auto",
        show_default=True,
        help="auto: JSON when the input starts with [ or {, else a text table.",
    ),
    click.option(
        "--x",
        "x_column",
        metavar="COL",
        show_default="x, else lon/lng/long/longitude/easting, else the first numeric column",
        help="CSV column of x (name or 1-based number).",
    ),
    click.option(
        "--y",
        "y_column",
        metavar="COL",
        show_default="y, else lat/latitude/northing, else the next numeric column",
        help="CSV column of y (name or 1-based number).",
    ),
    click.option("-q", "--quiet", is_flag=True, help="No warnings or progress on stderr."),
    click.option("--debug", is_flag=True, hidden=True, help="Show tracebacks."),
)


def output_option(func: F) -> F:
    """``-o/--output``: a file, replaced atomically, or ``-`` for stdout."""
    return click.option(
        "-o",
        "--output",
        default="-",
        show_default="-, stdout",
        metavar="PATH",
        type=PathText(),
        help="Output file, replaced whole once written.",
    )(func)


def precision_option(sampled: bool = False) -> Callable[[F], F]:
    """``--precision``; for ``sample`` its default also keeps the sampling's bound."""
    rule = "the fewest whose rounding is within 1e-4 of the extent"
    if sampled:
        rule += ", and within a tenth of --tolerance or --spacing/1000"
    return click.option(
        "--precision",
        type=click.IntRange(0, 17),
        default=None,
        show_default=rule,
        metavar="P",
        help="Decimals in the output (0 to 17).",
    )


y_down_option = click.option(
    "--y-down/--y-up",
    default=False,
    show_default="--y-up: svg and path write y negated; sample never negates",
    help="Input is already in SVG coordinates (y down).",
)
output_options = _stack(output_option, precision_option(), y_down_option)
sample_output_options = _stack(output_option, precision_option(sampled=True), y_down_option)
