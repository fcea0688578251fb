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

from .errors import REQUIRE, USAGE, UsageProblem, say
from .inputs import InputError, ReadOptions
from .output import (
    OutFolder,
    OutputError,
    out_dir_targets,
    refuse_overwriting_inputs,
    resolved,
    write_output,
)
from .pipeline import Built, CurveOptions, each_input, shown
from .progress import Progress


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
                f"warning: {shown(source)}: curve {item.name!r}: dropped {len(dropped)} "
                "repeated point(s)"
            )


def _gather(
    sources: list[str], opts: dict[str, Any], quiet: bool
) -> tuple[list[tuple[str, list[Built]]], list[str]]:
    """Every good input's curves, and the messages of the bad ones."""
    errors: list[str] = []
    good = []
    progress = Progress(len(sources), quiet)
    for source, built in each_input(sources, curve_options(opts, quiet), errors):
        _warn_dropped(source, built, quiet)
        good.append((source, built))
        progress.step()
    progress.done()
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
    """``--precision``, else the fewest decimals that keep 1e-4 of the extent."""
    from .numbers import MAX_PRECISION, default_precision
    from .render import extent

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
    return default_precision(size)


def run_path(sources: list[str], opts: dict[str, Any], quiet: bool) -> int:
    """``cardinal path``: one line of path data per curve."""
    from .render import path_bytes

    refuse_overwriting_inputs(opts["output"], sources)
    target = resolved(opts["output"])
    good, errors = _gather(sources, opts, quiet)
    if errors:
        return _fail(errors)
    lines: list[bytes] = []
    for _, built in good:
        precision = _precision(built, opts)
        lines.extend(path_bytes(item, precision, opts["y_down"]) + b"\n" for item in built)
    write_output(opts["output"], lines, target)
    return 0


def run_svg(sources: list[str], opts: dict[str, Any], quiet: bool) -> int:
    """``cardinal svg``: an SVG document per input."""
    from .render import svg_bytes, svg_options

    out_dir = opts["out_dir"]
    if out_dir is not None and not out_dir.strip():
        raise UsageProblem("--out-dir: an empty folder name (use . for this folder)")
    if out_dir is None and len(sources) > 1:
        raise UsageProblem("several inputs need --out-dir DIR (one SVG per input)")
    if out_dir is not None and opts["output"] != "-":
        raise UsageProblem("use either -o/--output or --out-dir, not both")
    settings = svg_options(opts)
    targets = out_dir_targets(out_dir, sources, ".svg") if out_dir is not None else [opts["output"]]
    for target in targets:
        refuse_overwriting_inputs(target, sources)
    where = dict(zip(sources, targets, strict=True))
    target = resolved(opts["output"])
    good, errors = _gather(sources, opts, quiet)
    if out_dir is None:
        if errors:
            return _fail(errors)
        ((source, built),) = good
        with about(source):
            document = svg_bytes(built, _precision(built, opts), opts, settings)
        write_output(opts["output"], [document], target)
        return 0
    # every input is tried: each failure is a line, the good files are written
    if good:
        folder = OutFolder(out_dir)
        try:
            for source, built in good:
                try:
                    with about(source):
                        document = svg_bytes(built, _precision(built, opts), opts, settings)
                    folder.write(os.path.basename(where[source]), [document])
                except (InputError, OutputError) as exc:
                    errors.append(str(exc))
        finally:
            folder.close()
    return _fail(errors) if errors else 0


def run_sample(sources: list[str], opts: dict[str, Any], quiet: bool) -> int:
    """``cardinal sample``: sampled polylines."""
    from .rounding import coarse_rounding, sample_precision
    from .samples import sample_chunks, sampling_of

    refuse_overwriting_inputs(opts["output"], sources)
    target = resolved(opts["output"])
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
    write_output(opts["output"], sample_chunks(named, how, opts), target)
    return 0


def run_check(sources: list[str], opts: dict[str, Any], quiet: bool) -> int:
    """``cardinal check``: the geometry report, and ``--require``."""
    from .checks import failed_requirements, report_bytes, reports_of

    refuse_overwriting_inputs(opts["output"], sources)
    target = resolved(opts["output"])
    good, errors = _gather(sources, opts, quiet)
    if errors:
        return _fail(errors)
    reports = reports_of(good, errors)
    if errors:
        return _fail(errors)
    write_output(opts["output"], [report_bytes(reports, opts["fmt"])], target)
    failures = failed_requirements(reports, opts["require"])
    for message in failures:
        say(message)
    return REQUIRE if failures else 0
