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
from .pipeline import Built, Input, build_curve, each_input, shown
from .read.model import InputCurve, InputError
from .requests import CheckRequest, PathRequest, Request, SampleRequest, SvgRequest


def _warn_dropped(source: str, built: list[Built], quiet: bool) -> None:
    if quiet:
        return
    for item in built:
        if item.dropping:
            dropped = item.curve.dropped
            say(
                f"warning: {shown(source)}: curve {quote(item.name)}: dropped {len(dropped)} "
                "repeated point(s)"
            )


def _gather(sources: list[str], request: Request) -> tuple[list[tuple[str, Input]], list[str]]:
    """Every good input's curves, and the messages of the bad ones."""
    from .write.rounding import coarse_for_simplify

    coarse = coarse_for_simplify(request.precision, request.curve.simplify)
    if coarse and not request.quiet and isinstance(request, PathRequest):
        say(coarse)  # path and svg write the curve; sample its polyline, check none
    errors: list[str] = []
    good = []
    line = progress.begin(len(sources), request.quiet)
    for source, built in each_input(sources, request.curve, errors):
        _warn_dropped(source, built, request.quiet)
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


def _precision(built: list[Built], request: Request) -> int:
    """``--precision``, else the fewest decimals that keep 1e-4 of the drawing's size.

    With ``--simplify TOL`` also ``TOL`` over its share (:data:`.write.rounding.SHARE`):
    rounding the control points moves the written curve by at most ``0.5 sqrt(2) 10^-P``,
    and the curve was fitted within the rest of ``TOL`` (:func:`.write.rounding.fitted`),
    so every input point is within ``TOL`` of the curve as written.
    """
    from .numtext.formatter import MAX_PRECISION, default_precision
    from .write.render import drawing_size
    from .write.rounding import SHARE, precision_advice, rounding_precision

    given = request.precision
    if given is not None:
        drawn = isinstance(request, PathRequest)  # sample says it of each curve it writes
        if drawn and not request.quiet and (size := drawing_size(built)) < 10.0**-given:
            say(f"warning: {built[0].source.source}: the drawing's extent {size:.3g} is below "
                f"what {given} decimals show: it may be written as a point "
                f"({precision_advice(given)})")  # fmt: skip
        return given
    size = drawing_size(built)
    if 0.5 * 10.0**-MAX_PRECISION > 1e-4 * size:
        raise InputError(
            built[0].source.source,
            None,
            f"the drawing's extent {size:.3g} is too small for fixed-point output with at most "
            f"{MAX_PRECISION} decimals; scale the input",
        )
    precision = default_precision(size)
    tolerance = request.curve.simplify
    if tolerance is not None:
        needed = rounding_precision(tolerance / SHARE["simplify"])
        precision = max(precision, MAX_PRECISION if needed is None else needed)
    return precision


@contextmanager
def _destination(output: str, sources: list[str]) -> Iterator[Destination]:
    """``-o``, looked at before any input is read (:class:`Destination`), closed at the end."""
    refuse_overwriting_inputs(output, sources)
    target = Destination(output)
    try:
        yield target
    finally:
        target.close()


def run_path(sources: list[str], request: PathRequest) -> int:
    """``cardinal path``: one line of path data per drawing unit (a curve, or a shape's rings)."""
    from .write.render import paths_of, unit_path_bytes, units_of

    with _destination(request.output, sources) as target:
        good, errors = _gather(sources, request)
        if errors:
            return _fail(errors)
        lines: list[bytes] = []
        for source, built in good:
            with about(source):
                precision = _precision(built, request)
                paths = paths_of(built, precision, request.y_down)
                for rings in units_of(built):  # a unit's text and a newline: not copied again
                    lines += (unit_path_bytes(rings, paths), b"\n")
        progress.writing()
        target.write(lines)
    return 0


def run_svg(sources: list[str], request: SvgRequest) -> int:
    """``cardinal svg``: an SVG document per input."""
    from .write.render import svg_options

    out_dir = request.out_dir
    if out_dir is not None and not out_dir.strip():
        raise UsageProblem("--out-dir: an empty folder name (use . for this folder)")
    if out_dir is None and len(sources) > 1:
        raise UsageProblem("several inputs need --out-dir DIR (one SVG per input)")
    if out_dir is not None and request.output != "-":
        raise UsageProblem("use either -o/--output or --out-dir, not both")
    settings = svg_options(request)
    if out_dir is not None:
        return _svg_files(sources, request, settings)
    with _destination(request.output, sources) as target:
        good, errors = _gather(sources, request)
        if errors:
            return _fail(errors)
        ((source, built),) = good
        progress.now(f"{shown(source)}: drawing")  # the overlays' searches run here
        document = _document(source, built, request, settings)
        progress.writing()
        target.write([document])
    return 0


def _document(source: str, built: list[Built], request: SvgRequest, settings: Any) -> bytes:
    from .write.render import svg_bytes

    with about(source):
        precision = _precision(built, request)
        return svg_bytes(built, precision, request, settings, _compared(built, request))


def _compared(built: list[Built], request: SvgRequest) -> list[tuple[Any, list[Built]]]:
    """``--compare``: each setting, and the same input curves built again with it.

    The main curves already warned; a simplified curve is compared on the
    points it kept (and their columns); a tension comparison overrides the
    input's tension column too.
    """
    if not request.compare:
        return []
    from dataclasses import replace

    from .write.overlays import parse_compare

    base = replace(request.curve, simplify=None, warn=False)
    sources = [_kept(b) for b in built]
    compared = []
    for setting in parse_compare(request.compare):
        if setting.bias is not None:
            options = replace(base, bias=setting.bias)
            again = [build_curve(s, options) for s in sources]
        else:
            options = replace(base, tension=setting.tension)
            again = [build_curve(replace(s, tension=None), options) for s in sources]
        compared.append((setting, again))
    return compared


def _kept(item: Built) -> InputCurve:
    """The input curve, or its points that ``--simplify`` kept (and their columns)."""
    from dataclasses import replace

    if item.simplified is None:
        return item.source
    kept = item.simplified.kept

    def rows(a: Any) -> Any:
        return None if a is None else a[kept]

    src = item.source
    return replace(src, points=src.points[kept], tangents=rows(src.tangents),
                   tension=rows(src.tension), bias=rows(src.bias))  # fmt: skip


def _svg_files(sources: list[str], request: SvgRequest, settings: Any) -> int:
    """``svg --out-dir``: every input is tried, each failure is a line, the good files written."""
    out_dir = request.out_dir
    assert out_dir is not None
    names, errors = out_dir_names(sources, ".svg")
    for name in names:
        if name is not None:
            refuse_overwriting_inputs(os.path.join(out_dir, name), sources)
    where = dict(zip(sources, names, strict=True))
    folder = OutFolder(out_dir)  # opened now: nothing swapped in while reading matters
    try:
        todo = [s for s in sources if where[s] is not None]
        good, bad = _gather(todo, request)
        errors += bad
        for source, built in good:
            name = where[source]
            assert name is not None
            try:
                progress.now(f"{shown(source)}: drawing")
                folder.write(name, [_document(source, built, request, settings)])
            except (InputError, OutputError) as exc:
                errors.append(str(exc))
    finally:
        folder.close()
    return _fail(errors) if errors else 0


def run_sample(sources: list[str], request: SampleRequest) -> int:
    """``cardinal sample``: sampled polylines."""
    from .write.polylines import sample_chunks, sampling_of
    from .write.rounding import coarse_rounding, sample_precision

    with _destination(request.output, sources) as target:
        how = sampling_of(request)
        warning = coarse_rounding(request.precision, how)
        if warning and not request.quiet:
            say(warning)
        good, errors = _gather(sources, request)
        if errors:
            return _fail(errors)
        named: list[tuple[Built, int]] = []
        for source, built in good:  # the input's precision, and each curve's own (below)
            with about(source):
                precision = sample_precision(_precision(built, request), request.precision, how)
            named += zip(built, _own_precisions(built, precision, request), strict=True)
        # streamed: every polyline (and every refusal) is made before the first piece
        progress.writing()
        target.write(sample_chunks(named, how, request, [built for _, built in good]))
    return 0


def _own_precisions(built: list[Built], precision: int, request: SampleRequest) -> list[int]:
    """A sampled curve keeps 1e-4 of its own size too (an islet beside a continent is
    not rounded away): the input's precision, raised for a curve much smaller than the
    drawing, unless ``--precision`` is given."""
    if request.precision is not None or not built:
        return [precision] * len(built)
    import numpy as np

    from .numtext.formatter import default_precisions

    box = np.array([item.bbox for item in built], dtype=np.float64).reshape(-1, 4)
    size = np.maximum(box[:, 2] - box[:, 0], box[:, 3] - box[:, 1])
    own = np.where(size > 0, np.maximum(default_precisions(size), precision), precision)
    return own.tolist()  # type: ignore[no-any-return]


def run_check(sources: list[str], request: CheckRequest) -> int:
    """``cardinal check``: the geometry report, and ``--require``."""
    from .write.report_set import failed_sets, set_json, set_reports, set_text
    from .write.report_text import failed_requirements, report_bytes, reports_of

    with _destination(request.output, sources) as target:
        good, errors = _gather(sources, request)
        if errors:
            return _fail(errors)
        reports = reports_of(good, errors)
        if errors:
            return _fail(errors)
        progress.now("checking the curves against each other")
        own = {r.key: (bool(r.report.simple), r.report.self_intersections) for r in reports}
        pairs, polygons = set_reports(good, own)
        if request.fmt == "json":
            sets = set_json(pairs, polygons)
        else:
            from .names import shown_text

            several = [shown_text(shown(s)) for s, b in good if len(b) > 1]
            sets = set_text(pairs, polygons, several)
        progress.writing()
        target.write([report_bytes(reports, request.fmt, sets)])
    failures = failed_requirements(reports, request.require)
    failures += failed_sets(pairs, polygons, request.require)
    for message in failures:
        say(message)
    return REQUIRE if failures else 0
