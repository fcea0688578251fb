"""``cardinal``: natural-bias cardinal splines from the command line.

Exit codes: 0 success, 1 a ``--require`` failed, 2 bad usage or bad input.
Every error is one line on stderr, ``cardinal: <file>:<place>: <what>``;
``--debug`` shows the traceback instead.  Heavy modules (numpy, svgwrite,
shapely) are imported inside the commands that need them.
"""

from __future__ import annotations

import os
import signal
import sys
import warnings
from collections.abc import Callable
from typing import TYPE_CHECKING, Any

import click

from .options import (
    FiniteRange,
    Group,
    PathText,
    curve_options,
    inputs_argument,
    output_option,
    output_options,
    sample_output_options,
)

if TYPE_CHECKING:
    from .requests import Request

# every example runs from any folder: its points come from stdin
SQUARE = "printf 'x,y\\n0,0\\n4,0\\n4,3\\n0,3\\n'"
EXAMPLES = {
    "svg": f"{SQUARE} | cardinal svg --closed -o square.svg",
    "path": "printf '0,0\\n1,1\\n2,0\\n' | cardinal path --tension 3",
    "sample": f"{SQUARE} | cardinal sample --closed --tolerance 0.01 --format geojson",
    "check": f"{SQUARE} | cardinal check --closed --require convex",
}
# cli.write.overlays.OVERLAYS, written out: the help does not import numpy
SHOW = (
    "points, polygon, tangents, handles, apex, inflections, intersections, comb, relaxed, "
    "bounded, kept"
)


def _epilog(command: str) -> str:
    return f"\b\nExample:\n  {EXAMPLES[command]}"


@click.group(cls=Group, context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(package_name="cardinal-spline", prog_name="cardinal")
def cardinal() -> None:
    """Cardinal splines with natural bias (Fletcher and McAllister).

    Reads point lists (CSV, TSV, JSON, GeoJSON; files or - for stdin) and
    writes exact cubic Beziers as SVG or path data, sampled polylines, or a
    geometry report.  Input is y-up; SVG output negates y unless --y-down.
    Higher tension means longer tangents (looser curves), the opposite of d3.
    """


def _command(name: str, short: str) -> Callable[[Callable[..., Any]], click.Command]:
    return cardinal.command(name, help=short, epilog=_epilog(name), short_help=short)


@_command("svg", "Write an SVG document per input.")
@inputs_argument
@curve_options
@output_options
@click.option(
    "--out-dir",
    type=PathText("dir"),
    metavar="DIR",
    show_default="none: one input, written to -o; DIR is created when missing",
    help="One SVG per input, named after its stem, in DIR.",
)
@click.option(
    "--stroke", default="black", show_default=True, metavar="COLOUR", help="Stroke colour."
)
@click.option(
    "--fill",
    default="none",
    show_default=True,
    metavar="COLOUR",
    help="Fill colour: a CSS name, #rgb, #rrggbb, #rrggbbaa, rgb(r, g, b), none.",
)
@click.option(
    "--stroke-width",
    default=None,
    metavar="W",
    show_default="1/500 of the drawing's larger side",
    help="Stroke width, in the input's units.",
)
@click.option(
    "--width",
    default=None,
    metavar="LENGTH",
    show_default="800 on the larger side, the other in proportion",
    help="Width attribute: a number with an optional unit (px, mm, cm, in, pt, pc, %).",
)
@click.option(
    "--height",
    default=None,
    metavar="LENGTH",
    show_default="in proportion to --width, else 800 on the larger side",
    help="Height attribute.",
)
@click.option(
    "--show",
    default="",
    show_default="none",
    metavar="LIST",
    help=f"Overlays, comma-separated: any of {SHOW}.",
)
@click.option(
    "--compare",
    default=None,
    show_default="none",
    metavar="SETTING",
    help="Draw the points again with bias none, natural or manual, or tension=T1,T2,...",
)
@click.pass_context
def svg(ctx: click.Context, /, inputs: tuple[str, ...], **opts: Any) -> None:
    from .commands import run_svg
    from .requests import SvgRequest

    _finish(ctx, run_svg, SvgRequest, inputs, opts)


@_command("path", "Print path data (the d attribute), one line per curve.")
@inputs_argument
@curve_options
@output_options
@click.pass_context
def path(ctx: click.Context, /, inputs: tuple[str, ...], **opts: Any) -> None:
    from .commands import run_path
    from .requests import PathRequest

    _finish(ctx, run_path, PathRequest, inputs, opts)


@_command("sample", "Write sampled polylines.")
@inputs_argument
@curve_options
@sample_output_options
@click.option(
    "--per-segment",
    type=click.IntRange(min=1, max=100_000),
    metavar="N",
    show_default="16, unless --spacing or --tolerance",
    help="N points per segment.",
)
@click.option(
    "--spacing",
    type=FiniteRange(min=0, min_open=True),
    metavar="D",
    help="Points every D of arc length.",
)
@click.option(
    "--tolerance",
    type=FiniteRange(min=0, min_open=True),
    metavar="E",
    help="Adaptive: the written polyline within E of the curve.",
)
@click.option(
    "--format",
    "fmt",
    type=click.Choice(["csv", "json", "geojson", "wkt"]),
    default="csv",
    show_default=True,
)
@click.option(
    "--columns",
    default="",
    show_default="x,y only",
    metavar="LIST",
    help="Extra columns: any of segment,s,curvature (comma-separated).",
)
@click.pass_context
def sample(ctx: click.Context, /, inputs: tuple[str, ...], **opts: Any) -> None:
    from .commands import run_sample
    from .requests import SampleRequest

    _finish(ctx, run_sample, SampleRequest, inputs, opts)


@_command("check", "Report convexity, crossings, inflections, area, length.")
@inputs_argument
@curve_options
@output_option
@click.option(
    "--format", "fmt", type=click.Choice(["text", "json"]), default="text", show_default=True
)
@click.option(
    "--require",
    multiple=True,
    type=click.Choice(["convex", "simple", "contains-polygon", "disjoint"]),
    show_default="nothing",
    help="Exit 1 when a curve lacks this property, or (disjoint) when two curves of one "
    "input cross or touch (repeatable).",
)
@click.pass_context
def check(ctx: click.Context, /, inputs: tuple[str, ...], **opts: Any) -> None:
    from .commands import run_check
    from .requests import CheckRequest

    _finish(ctx, run_check, CheckRequest, inputs, opts)


def _finish(
    ctx: click.Context,
    run: Callable[..., int],
    kind: type[Request],
    inputs: tuple[str, ...],
    opts: Any,
) -> None:
    """The one boundary where failures become messages and exit codes.

    Click's values become the typed request ``kind`` here, after the refusals
    that look at several options at once; ``run`` sees only the request.
    """
    from .errors import UsageProblem, closed_pipe, report_failure
    from .options import refuse_idle_bound, refuse_idle_ends, request_of, resolve_bias

    sources = list(inputs) or ["-"]
    debug = opts.pop("debug")
    try:
        resolve_bias(opts)
        refuse_idle_bound(opts)
        refuse_idle_ends(opts)
        if sources.count("-") > 1:
            raise UsageProblem("stdin (-) can be read only once; name it once")
        request = request_of(kind, opts, quiet=opts.pop("quiet"))
        code = run(sources, request)
    except BrokenPipeError:
        code = closed_pipe()
    except Exception as exc:  # noqa: BLE001 - the boundary: every failure is one line
        if debug:
            raise
        code = report_failure(exc)
    finally:
        from .progress import finish

        finish()  # before any message: the line is wiped first
    ctx.exit(code)


# the signals that stop a run: Ctrl-C, timeout/systemd/CI cancellation, a closed terminal
STOPPING = (signal.SIGINT, signal.SIGTERM, signal.SIGHUP)


def main() -> None:
    """Console script entry point: exit 128 + the signal's number on SIGINT, SIGTERM, SIGHUP."""
    # no linear algebra here: one OpenBLAS thread saves its start-up per core
    os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
    # the last line of defence of the one-line stderr contract: numpy's
    # floating-point warnings never reach the user
    warnings.filterwarnings("ignore", category=RuntimeWarning)
    from .errors import Stopped, say, stop_on
    from .output import drop_stdout

    for signum in STOPPING:
        signal.signal(signum, stop_on)
    if sys.stdout is None and any(a in ("-h", "--help", "--version") for a in sys.argv[1:]):
        say("stdout is closed; nothing to show the help or version on")
        raise SystemExit(2)
    try:
        cardinal(prog_name="cardinal")
    except OSError as exc:  # click's own output (help, version) to a full disk, say
        drop_stdout()
        say(f"<stdout>: cannot write: {exc.strerror}")
        raise SystemExit(2) from None
    except Stopped as stopped:
        # the partial file is gone (every write cleans up on the way out): the shell's code
        raise SystemExit(128 + stopped.signum) from None
    except SystemExit as exc:
        # click exits 1 when its own output (--help, --version, a usage message) meets a
        # closed pipe, and it says so by wrapping stdout; a closed pipe is exit 0 here
        if exc.code == 1 and type(sys.stdout).__name__ == "_PacifyFlushWrapper":
            from .errors import closed_pipe

            raise SystemExit(closed_pipe()) from None
        raise


if __name__ == "__main__":
    main()
