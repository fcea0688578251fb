"""The options shared by the commands, with the library's words and defaults."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, TypeVar

import click

F = TypeVar("F", bound=Callable[..., Any])

TANGENTS = ["catmull-rom", "centripetal", "chordal", "bisector", "given"]
BIASES = ["natural", "none", "manual"]


def _stack(*decorators: Callable[[F], F]) -> Callable[[F], F]:
    def apply(func: F) -> F:
        for decorator in reversed(decorators):
            func = decorator(func)
        return func

    return apply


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
        default="natural",
        show_default=True,
        help="Tangent magnitudes.",
    ),
    click.option(
        "--bias-value",
        type=click.FloatRange(-1, 1, min_open=True, max_open=True),
        default=0.0,
        show_default=True,
        metavar="B",
        help="b in (-1, 1) for --bias manual.",
    ),
    click.option(
        "--tension",
        type=click.FloatRange(min=0),
        default=None,
        metavar="T",
        help="t >= 0 (default 2 for natural, 1 otherwise; a tension column overrides).",
    ),
    click.option(
        "--closed/--open",
        default=None,
        help="Override what the input says.",
    ),
    click.option(
        "--ends",
        type=click.Choice(["parabola", "paper"]),
        default="parabola",
        show_default=True,
        help="End rule of open curves.",
    ),
    click.option(
        "--keep-simple",
        is_flag=True,
        help="Lower the tension where the curve crosses itself (a simple input stays simple).",
    ),
    click.option(
        "--input-format",
        type=click.Choice(["auto", "csv", "json", "geojson"]),
        default="auto",
        show_default=True,
    ),
    click.option("--x", "x_column", metavar="COL", help="CSV column of x (name or number)."),
    click.option("--y", "y_column", metavar="COL", help="CSV column of y (name or number)."),
    click.option("-q", "--quiet", is_flag=True, help="No warnings or progress on stderr."),
    click.option("--debug", is_flag=True, hidden=True, help="Show tracebacks."),
)

output_options = _stack(
    click.option("-o", "--output", default="-", metavar="PATH", help="Output file (- is stdout)."),
    click.option(
        "--precision",
        type=click.IntRange(0, 17),
        default=None,
        metavar="P",
        help="Decimals (default: within 1e-4 of the drawing's extent).",
    ),
    click.option(
        "--y-down/--y-up",
        default=False,
        help="Input is already in SVG coordinates (y down).",
    ),
)
