"""The four commands: read, build, format, write.  No maths here.

Outputs are computed whole before anything is written, except ``sample``'s
text, which is formatted block by block as it is written (its polylines, and
every refusal, are made first; a file is still replaced atomically).
``path``, ``sample`` and ``check`` write every curve of every input to one
output; when any input is bad, every bad input is reported, nothing is written
and the exit code is 2 (an incomplete file would look up to date to Make).  ``svg --out-dir`` writes
one file per good input and still exits 2 when any input was bad.
"""

from __future__ import annotations

import os
from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any

from . import progress
from .errors import REQUIRE, USAGE, UsageProblem, say
from .files import OutFolder, OutputError, out_dir_names
from .names import quote
from .output import Destination, refuse_overwriting_inputs
from .pipeline import Built, CurveOptions, each_input, shown
from .read.model import InputError, ReadOptions


def curve_options(opts: dict[str, Any], quiet: bool = False) -> CurveOptions:
    """The library's keywords from the command line's options."""
    read = ReadOptions(
        input_format=opts["input_format"],
        x=opts["x_column"],
        y=opts["y_column"],
        closed=opts["closed"],
        need_tangents=opts["tangents"] == "given",
    )
    return CurveOptions(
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


def _warn_dropped(source: str, built: list[Built], quiet: bool) -> None:
    if quiet:
        return
    for item in built:
        dropped = item.curve.dropped
        if dropped:
            say(
                f"warning: {shown(source)}: curve {quote(item.name)}: dropped {len(dropped)} "
                "repeated point(s)"
            )


def _gather(
    sources: list[str], opts: dict[str, Any], quiet: bool
) -> tuple[list[tuple[str, list[Built]]], list[str]]:
    """Every good input's curves, and the messages of the bad ones."""
    errors: list[str] = []
    good = []
    line = progress.begin(len(sources), quiet)
    for source, built in each_input(sources, curve_options(opts, quiet), errors):
        _warn_dropped(source, built, quiet)
        good.append((source, built))
        line.step()
    return good, errors


def _fail(errors: list[str]) -> int:
    for message in errors:
        say(message)
    return USAGE


@contextmanager
def about(source: str) -> Iterator[None]:
    """A failure of the library or a writer on one input becomes that input's error."""
    try:
        yield
    except ValueError as exc:  # SplineError too; InputError is not one
        raise InputError(shown(source), None, str(exc)) from None


def _precision(built: list[Built], opts: dict[str, Any]) -> int:
    """``--precision``, else the fewest decimals that keep 1e-4 of the extent.

    With ``--simplify TOL`` also a tenth of ``TOL``: rounding the control points
    moves the written curve by at most ``0.5 sqrt(2) 10^-P``.
    """
    from .numtext.formatter import MAX_PRECISION, default_precision
    from .write.render import extent
    from .write.rounding import rounding_precision

    given: int | None = opts.get("precision")
    if given is not None:
        return given
    size = extent(built)
    if 0.5 * 10.0**-MAX_PRECISION > 1e-4 * size:
        raise InputError(
            built[0].source.source,
            None,
            f"the drawing's extent {size:.3g} is too small for fixed-point output with at most "
            f"{MAX_PRECISION} decimals; scale the input",
        )
    precision = default_precision(size)
    tolerance = opts.get("simplify")
    if tolerance is not None:
        needed = rounding_precision(tolerance / 10)
        precision = max(precision, MAX_PRECISION if needed is None else needed)
    return precision


@contextmanager
def _destination(opts: dict[str, Any], sources: list[str]) -> Iterator[Destination]:
    """``-o``, looked at before any input is read (:class:`Destination`), closed at the end."""
    refuse_overwriting_inputs(opts["output"], sources)
    target = Destination(opts["output"])
    try:
        yield target
    finally:
        target.close()


def run_path(sources: list[str], opts: dict[str, Any], quiet: bool) -> int:
    """``cardinal path``: one line of path data per curve."""
    from .write.render import path_bytes

    with _destination(opts, sources) as target:
        good, errors = _gather(sources, opts, quiet)
        if errors:
            return _fail(errors)
        lines: list[bytes] = []
        for source, built in good:
            with about(source):
                precision = _precision(built, opts)
                lines.extend(path_bytes(item, precision, opts["y_down"]) + b"\n" for item in built)
        progress.writing()
        target.write(lines)
    return 0


def run_svg(sources: list[str], opts: dict[str, Any], quiet: bool) -> int:
    """``cardinal svg``: an SVG document per input."""
    from .write.render import svg_options

    out_dir = opts["out_dir"]
    if out_dir is not None and not out_dir.strip():
        raise UsageProblem("--out-dir: an empty folder name (use . for this folder)")
    if out_dir is None and len(sources) > 1:
        raise UsageProblem("several inputs need --out-dir DIR (one SVG per input)")
    if out_dir is not None and opts["output"] != "-":
        raise UsageProblem("use either -o/--output or --out-dir, not both")
    settings = svg_options(opts)
    if out_dir is not None:
        return _svg_files(sources, opts, quiet, settings)
    with _destination(opts, sources) as target:
        good, errors = _gather(sources, opts, quiet)
        if errors:
            return _fail(errors)
        ((source, built),) = good
        progress.writing()
        target.write([_document(source, built, opts, settings)])
    return 0


def _document(source: str, built: list[Built], opts: dict[str, Any], settings: Any) -> bytes:
    from .write.render import svg_bytes

    with about(source):
        return svg_bytes(built, _precision(built, opts), opts, settings)


def _svg_files(sources: list[str], opts: dict[str, Any], quiet: bool, settings: Any) -> int:
    """``svg --out-dir``: every input is tried, each failure is a line, the good files written."""
    out_dir = opts["out_dir"]
    names, errors = out_dir_names(sources, ".svg")
    for name in names:
        if name is not None:
            refuse_overwriting_inputs(os.path.join(out_dir, name), sources)
    where = dict(zip(sources, names, strict=True))
    folder = OutFolder(out_dir)  # opened now: nothing swapped in while reading matters
    try:
        todo = [s for s in sources if where[s] is not None]
        good, bad = _gather(todo, opts, quiet)
        errors += bad
        for source, built in good:
            name = where[source]
            assert name is not None
            try:
                folder.write(name, [_document(source, built, opts, settings)])
            except (InputError, OutputError) as exc:
                errors.append(str(exc))
    finally:
        folder.close()
    return _fail(errors) if errors else 0


def run_sample(sources: list[str], opts: dict[str, Any], quiet: bool) -> int:
    """``cardinal sample``: sampled polylines."""
    from .write.polylines import sample_chunks, sampling_of
    from .write.rounding import coarse_rounding, sample_precision

    with _destination(opts, sources) as target:
        how = sampling_of(opts)
        warning = coarse_rounding(opts["precision"], how)
        if warning and not quiet:
            say(warning)
        good, errors = _gather(sources, opts, quiet)
        if errors:
            return _fail(errors)
        named = [
            (item, sample_precision(_precision(built, opts), opts["precision"], how))
            for _, built in good
            for item in built
        ]
        # streamed: every polyline (and every refusal) is made before the first piece
        progress.writing()
        target.write(sample_chunks(named, how, opts))
    return 0


def run_check(sources: list[str], opts: dict[str, Any], quiet: bool) -> int:
    """``cardinal check``: the geometry report, and ``--require``."""
    from .write.report_text import failed_requirements, report_bytes, reports_of

    with _destination(opts, sources) as target:
        good, errors = _gather(sources, opts, quiet)
        if errors:
            return _fail(errors)
        reports = reports_of(good, errors)
        if errors:
            return _fail(errors)
        progress.writing()
        target.write([report_bytes(reports, opts["fmt"])])
    failures = failed_requirements(reports, opts["require"])
    for message in failures:
        say(message)
    return REQUIRE if failures else 0
