"""``cardinal``: natural-bias cardinal splines from the command line.

Exit codes: 0 success, 1 a ``--require`` failed, 2 bad usage or bad input.
Every error is one line on stderr, ``cardinal: <file>:<place>: <what>``;
``--debug`` shows the traceback instead.  Heavy modules (numpy, svgwrite,
shapely) are imported inside the commands that need them.
"""

from __future__ import annotations

import os
import warnings
from collections.abc import Callable
from typing import Any

import click

from .options import curve_options, output_options

EXAMPLES = {
    "svg": "cardinal svg samples/hexagon.csv -o hexagon.svg",
    "path": "printf '0,0\\n1,1\\n2,0\\n' | cardinal path --tension 3",
    "sample": "cardinal sample samples/hexagon.csv --per-segment 8 --format csv",
    "check": "cardinal check samples/pentagram.json --format json --require simple",
}


def _epilog(command: str) -> str:
    return f"\b\nExample:\n  {EXAMPLES[command]}"


@click.group(context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(package_name="cardinal-spline", prog_name="cardinal")
def cardinal() -> None:
    """Cardinal splines with natural bias (Fletcher and McAllister).

    Reads point lists (CSV, TSV, JSON, GeoJSON; files or - for stdin) and
    writes exact cubic Beziers as SVG or path data, sampled polylines, or a
    geometry report.  Input is y-up; SVG output negates y unless --y-down.
    """


def _command(name: str, short: str) -> Callable[[Callable[..., Any]], click.Command]:
    return cardinal.command(name, help=short, epilog=_epilog(name), short_help=short)


@_command("svg", "Write an SVG document per input.")
@click.argument("inputs", nargs=-1, metavar="[INPUT]...")
@curve_options
@output_options
@click.option("--out-dir", type=click.Path(file_okay=False), help="One SVG per input here.")
@click.option("--stroke", default="black", show_default=True, help="Stroke colour.")
@click.option("--fill", default="none", show_default=True, help="Fill colour.")
@click.option("--stroke-width", default=None, help="Stroke width (default: 1/500 of the view).")
@click.option("--width", default=None, help="Width attribute, e.g. 800 or 120mm.")
@click.option("--height", default=None, help="Height attribute.")
@click.option(
    "--show",
    default="",
    metavar="LIST",
    help="Overlays, comma-separated: any of points,polygon,tangents,handles,apex,"
    "inflections,intersections,comb.",
)
@click.option(
    "--compare",
    default=None,
    metavar="SETTING",
    help="Draw the points again with bias none, natural or manual, or tension=T1,T2,...",
)
@click.pass_context
def svg(ctx: click.Context, /, inputs: tuple[str, ...], **opts: Any) -> None:
    from .commands import run_svg

    _finish(ctx, run_svg, inputs, opts)


@_command("path", "Print path data (the d attribute), one line per curve.")
@click.argument("inputs", nargs=-1, metavar="[INPUT]...")
@curve_options
@output_options
@click.pass_context
def path(ctx: click.Context, /, inputs: tuple[str, ...], **opts: Any) -> None:
    from .commands import run_path

    _finish(ctx, run_path, inputs, opts)


@_command("sample", "Write sampled polylines.")
@click.argument("inputs", nargs=-1, metavar="[INPUT]...")
@curve_options
@output_options
@click.option("--per-segment", type=click.IntRange(min=1, max=100_000), help="N per segment.")
@click.option("--spacing", type=click.FloatRange(min=0, min_open=True), help="Arc length D.")
@click.option("--tolerance", type=click.FloatRange(min=0, min_open=True), help="Max distance E.")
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
    metavar="LIST",
    help="Extra columns: any of segment,s,curvature (comma-separated).",
)
@click.pass_context
def sample(ctx: click.Context, /, inputs: tuple[str, ...], **opts: Any) -> None:
    from .commands import run_sample

    _finish(ctx, run_sample, inputs, opts)


@_command("check", "Report convexity, crossings, inflections, area, length.")
@click.argument("inputs", nargs=-1, metavar="[INPUT]...")
@curve_options
@click.option("-o", "--output", default="-", metavar="PATH", help="Output file (- is stdout).")
@click.option("--format", "fmt", type=click.Choice(["text", "json"]), default="text")
@click.option(
    "--require",
    multiple=True,
    type=click.Choice(["convex", "simple", "contains-polygon"]),
    help="Exit 1 when a curve lacks this property (repeatable).",
)
@click.pass_context
def check(ctx: click.Context, /, inputs: tuple[str, ...], **opts: Any) -> None:
    from .commands import run_check

    _finish(ctx, run_check, inputs, opts)


def _finish(
    ctx: click.Context, run: Callable[..., int], inputs: tuple[str, ...], opts: Any
) -> None:
    """The one boundary where failures become messages and exit codes."""
    from .errors import report_failure

    sources = list(inputs) or ["-"]
    debug = opts.pop("debug")
    try:
        code = run(sources, opts, quiet=opts.pop("quiet"))
    except Exception as exc:  # noqa: BLE001 - the boundary: every failure is one line
        if debug:
            raise
        code = report_failure(exc)
    ctx.exit(code)


def main() -> None:
    """Console script entry point."""
    # no linear algebra here: one OpenBLAS thread saves its start-up per core
    os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
    # the last line of defence of the one-line stderr contract: numpy's
    # floating-point warnings never reach the user
    warnings.filterwarnings("ignore", category=RuntimeWarning)
    cardinal(prog_name="cardinal")


if __name__ == "__main__":
    main()
