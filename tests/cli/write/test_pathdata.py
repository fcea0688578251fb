"""cli.write.pathdata: goldens for a hand-made curve, a Python reference, and split chunks."""

import re

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from cli.write import pathdata
from cli.write.pathdata import drawn_bbox, path_data, split_path

# a cubic, then a quadratic with apex (5, -1.5), then (closed only) back to the start
SEG = np.array(
    [
        [[0, 0], [1, 2], [3, 2], [4, 0]],
        [[4, 0], [4 + 2 / 3, -1], [6 - 2 / 3, 1 - 5 / 3], [6, 1]],
        [[6, 1], [4, 2.5], [1, 1], [0, 0]],
    ],
    dtype=float,
)
QUAD = np.array([False, True, False])
APEX = np.array([[np.nan, np.nan], [5, -1.5], [np.nan, np.nan]])

NUMBER = r"-?\d+(?:\.\d+)?"
PAIR = rf"{NUMBER},{NUMBER}"
SYNTAX = re.compile(rf"M{PAIR}(?:C{PAIR} {PAIR} {PAIR}|Q{PAIR} {PAIR})*Z?")


def test_open_golden_y_up_and_y_down():
    seg, quad, apex = SEG[:2], QUAD[:2], APEX[:2]
    assert path_data(seg, quad, apex, False, 3) == b"M0,0C1,-2 3,-2 4,0Q5,1.5 6,-1"
    assert path_data(seg, quad, apex, False, 3, y_down=True) == b"M0,0C1,2 3,2 4,0Q5,-1.5 6,1"


def test_closed_golden():
    assert path_data(SEG, QUAD, APEX, True, 2) == b"M0,0C1,-2 3,-2 4,0Q5,1.5 6,-1C4,-2.5 1,-1 0,0Z"
    assert path_data(SEG, QUAD, APEX, True, 2, y_down=True) == (
        b"M0,0C1,2 3,2 4,0Q5,-1.5 6,1C4,2.5 1,1 0,0Z"
    )


def test_all_cubic_when_nothing_is_quadratic():
    text = path_data(SEG[:2], np.zeros(2, bool), APEX[:2], False, 4)
    assert text == b"M0,0C1,-2 3,-2 4,0C4.6667,1 5.3333,0.6667 6,-1"


def test_precision_rounds_the_coordinates():
    assert path_data(SEG[1:2], np.zeros(1, bool), APEX[1:2], False, 0) == b"M4,0C5,1 5,1 6,-1"


def reference(seg, quad, apex, closed, p, y_down):
    """Python, one number at a time: the independent path data."""

    def f(x):
        t = format(float(x), f".{p}f")
        t = t.rstrip("0").rstrip(".") if "." in t else t
        return "0" if t == "-0" else t

    s = 1.0 if y_down else -1.0

    def pair(q):
        return f"{f(q[0])},{f(s * q[1])}"

    out = ["M" + pair(seg[0, 0])]
    for i in range(len(seg)):
        if quad[i]:
            out.append(f"Q{pair(apex[i])} {pair(seg[i, 3])}")
        else:
            out.append(f"C{pair(seg[i, 1])} {pair(seg[i, 2])} {pair(seg[i, 3])}")
    return ("".join(out) + ("Z" if closed else "")).encode()


@st.composite
def curves(draw, max_k=150):
    """Joined random segments (numpy draws them: fast), quadratic in runs or shuffled."""
    k = draw(st.integers(1, max_k))
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    seg = rng.uniform(-1, 1, size=(k, 4, 2)) * 10.0 ** draw(st.integers(-3, 6))
    seg[rng.random(seg.shape) < 0.05] = 0.0  # zeros and negative zeros
    seg[1:, 0] = seg[:-1, 3]
    if draw(st.booleans()):
        quad = rng.random(k) < draw(st.floats(0, 1))
    else:
        quad = np.arange(k) >= draw(st.integers(0, k))
    apex = np.where(quad[:, None], rng.uniform(-1, 1, size=(k, 2)), np.nan)
    return seg, quad, apex


@settings(max_examples=80, deadline=None)
@given(curves(), st.booleans(), st.integers(0, 8), st.booleans())
def test_matches_the_python_reference(curve, closed, p, y_down):
    seg, quad, apex = curve
    text = path_data(seg, quad, apex, closed, p, y_down)
    assert text == reference(seg, quad, apex, closed, p, y_down)
    assert SYNTAX.fullmatch(text.decode())


def test_many_runs_take_the_masked_table_and_agree():
    k = 4 * pathdata._MAX_RUNS
    rng = np.random.default_rng(3)
    seg = rng.uniform(-50, 50, size=(k, 4, 2))
    quad = np.arange(k) % 2 == 0  # k runs: the masked table
    apex = rng.uniform(-50, 50, size=(k, 2))
    assert path_data(seg, quad, apex, True, 5) == reference(seg, quad, apex, True, 5, False)


def last_point(chunk):
    return chunk.rsplit(b" ", 1)[-1]


@settings(max_examples=80, deadline=None)
@given(curves(max_k=60), st.booleans(), st.integers(0, 6), st.integers(40, 600))
def test_split_chunks_fit_and_rebuild_the_path(curve, closed, p, limit):
    seg, quad, apex = curve
    whole = path_data(seg, quad, apex, closed, p)
    try:
        chunks = split_path(seg, quad, apex, closed, p, limit=limit)
    except ValueError as e:  # a single segment longer than the limit
        assert "limit" in str(e)
        return
    assert all(len(c) <= limit for c in chunks)
    if len(whole) <= limit:
        assert chunks == [whole]
        return
    assert chunks[0].startswith(whole[: whole.index(b"C" if not quad[0] else b"Q")])
    rest = [c[c.index(re.search(rb"[CQ]", c).group()) :] for c in chunks]
    body = whole[:-1] if closed else whole
    assert chunks[0][: len(chunks[0]) - len(rest[0])] + b"".join(rest) == body
    for prev, nxt in zip(chunks, chunks[1:], strict=False):
        move = nxt[1 : nxt.index(re.search(rb"[CQ]", nxt).group())]
        assert move == last_point(prev)  # each subpath starts where the last one ended
    assert all(SYNTAX.fullmatch(c.decode()) and not c.endswith(b"Z") for c in chunks)


def test_split_golden():
    chunks = split_path(SEG, QUAD, APEX, True, 2, limit=22)
    assert chunks == [b"M0,0C1,-2 3,-2 4,0", b"M4,0Q5,1.5 6,-1", b"M6,-1C4,-2.5 1,-1 0,0"]
    assert split_path(SEG, QUAD, APEX, True, 2) == [path_data(SEG, QUAD, APEX, True, 2)]


def test_split_refuses_a_limit_below_one_segment():
    with pytest.raises(ValueError, match="limit"):
        split_path(SEG, QUAD, APEX, False, 2, limit=10)
    with pytest.raises(ValueError, match="limit"):
        split_path(SEG, QUAD, APEX, False, 2, limit=0)


@pytest.mark.parametrize(
    ("seg", "quad", "apex", "message"),
    [
        (SEG[:, :3], QUAD, APEX, "segments"),
        (SEG[:0], QUAD[:0], APEX[:0], "segments"),
        (SEG, QUAD[:2], APEX, "quadratic"),
        (SEG, QUAD.astype(int), APEX, "quadratic"),
        (SEG, QUAD, APEX[:2], "apex"),
        (np.where(np.arange(3)[:, None, None] == 2, np.nan, SEG), QUAD, APEX, "finite"),
        (SEG, QUAD, np.full((3, 2), np.nan), "finite"),
    ],
)
def test_bad_input(seg, quad, apex, message):
    with pytest.raises(ValueError, match=message):
        path_data(seg, quad, apex, False, 2)


def test_flags_must_be_bools():
    with pytest.raises(ValueError, match="closed"):
        path_data(SEG, QUAD, APEX, 1, 2)
    with pytest.raises(ValueError, match="y_down"):
        path_data(SEG, QUAD, APEX, True, 2, y_down="yes")


def test_drawn_bbox():
    assert drawn_bbox((1.0, -2.0, 3.0, 4.0)) == (1.0, -4.0, 3.0, 2.0)
    assert drawn_bbox((1.0, -2.0, 3.0, 4.0), y_down=True) == (1.0, -2.0, 3.0, 4.0)
    with pytest.raises(ValueError, match="bbox"):
        drawn_bbox((3.0, 0.0, 1.0, 1.0))


def greedy_split(seg, quad, apex, closed, p, limit):
    """The chunks cut from the whole path data: before the last command letter that fits."""
    whole = path_data(seg, quad, apex, closed, p)
    if len(whole) <= limit:
        return [whole]
    start = whole[: re.search(rb"[CQ]", whole).start()]
    rows = whole[len(start) :].removesuffix(b"Z") if closed else whole[len(start) :]
    points = [start[1:]] + [m.group(1) for m in re.finditer(rb"[CQ][^CQ]* ([^ CQ]+)", rows)]
    chunks, pos, index = [], 0, 0
    while pos < len(rows):
        move = b"M" + points[index]
        room = limit - len(move)
        end = len(rows)
        if end - pos > room:
            end = max(
                rows.rfind(b"C", pos + 1, pos + room + 1), rows.rfind(b"Q", pos + 1, pos + room + 1)
            )
            if end < 0:
                raise ValueError("limit")
        chunks.append(move + rows[pos:end])
        index += rows.count(b"C", pos, end) + rows.count(b"Q", pos, end)
        pos = end
    return chunks


@settings(max_examples=80, deadline=None)
@given(curves(max_k=60), st.booleans(), st.integers(0, 4), st.integers(30, 400), st.integers(1, 9))
def test_split_in_pieces_equals_the_cuts_of_the_whole_path(curve, closed, p, limit, piece):
    seg, quad, apex = curve
    old = pathdata.PIECE
    pathdata.PIECE = piece  # pieces of a few segments: cuts fall inside and between them
    try:
        try:
            chunks = split_path(seg, quad, apex, closed, p, limit=limit)
        except ValueError:
            chunks = None
    finally:
        pathdata.PIECE = old
    try:
        expected = greedy_split(seg, quad, apex, closed, p, limit)
    except ValueError:
        expected = None
    assert chunks == expected


def test_a_long_mixed_curve_in_pieces():
    # many segments alternating C and Q: pieces and row prefixes
    k = 40_000
    rng = np.random.default_rng(11)
    seg = rng.uniform(-30, 30, size=(k, 4, 2))
    seg[1:, 0] = seg[:-1, 3]
    quad = rng.random(k) < 0.9
    apex = rng.uniform(-30, 30, size=(k, 2))
    text = path_data(seg, quad, apex, True, 3)
    assert text == reference(seg, quad, apex, True, 3, False)
    chunks = split_path(seg, quad, apex, True, 3, limit=100_000)
    assert chunks == greedy_split(seg, quad, apex, True, 3, 100_000)
    assert len(chunks) > 5


@settings(max_examples=60, deadline=None)
@given(
    st.lists(
        st.tuples(
            st.lists(st.tuples(st.integers(-50, 50), st.integers(-50, 50)), min_size=3,
                     max_size=9, unique=True),
            st.booleans(),
        ),
        min_size=1, max_size=6,
    ),
    st.integers(0, 6),
    st.booleans(),
)  # fmt: skip
def test_a_set_formatted_at_once_is_each_curves_path_data(curves, precision, y_down):
    from cli.write.pathdata import path_data, set_path_data
    from spline import build_set

    built = build_set([np.array(p, dtype=float) / 7 for p, _ in curves],
                      closed=[c for _, c in curves])  # fmt: skip
    quad = np.concatenate([c.quadratic for c in built.curves])
    apex = np.concatenate([c.apex for c in built.curves])
    got = set_path_data(built.segments, quad, apex, built.offsets, built.closed, precision, y_down)
    want = [path_data(c.segments, c.quadratic, c.apex, c.closed, precision, y_down)
            for c in built.curves]  # fmt: skip
    assert got == want


@pytest.mark.parametrize("long", [False, True])
def test_a_whole_set_is_drawn_from_its_arrays_as_curve_by_curve(long):
    """cli.write.render.paths_of: the curves of a set, every one in order, are formatted from
    the set's arrays (no curve of it made); a part of a set, or a set with a curve too long
    to format with the rest, curve by curve: the same bytes."""
    from cli.pipeline import Built
    from cli.read.model import InputCurve
    from cli.write.render import _SET_SEGMENTS, paths_of
    from spline import build, build_set

    rng = np.random.default_rng(3)
    points = [rng.normal(size=(int(n), 2)).cumsum(axis=0) for n in rng.integers(2, 30, 40)]
    if long:
        points[5] = rng.normal(size=(_SET_SEGMENTS + 9, 2)).cumsum(axis=0)
    closed = [len(p) > 3 and j % 3 == 0 for j, p in enumerate(points)]
    done = build_set(points, closed=closed)
    items = [InputCurve(f"c{j}", p, c, None, None, None, "-", "$")
             for j, (p, c) in enumerate(zip(points, closed, strict=True))]  # fmt: skip
    members = [Built.of_set(item, done, j, None) for j, item in enumerate(items)]
    alone = [Built(item, build(item.points, closed=item.closed)) for item in items]
    for precision, y_down in ((3, False), (0, True)):
        got = paths_of(members, precision, y_down)
        want = paths_of(alone, precision, y_down)
        assert [got[id(b)] for b in members] == [want[id(b)] for b in alone]
        part = paths_of(members[1:], precision, y_down)  # not the whole set
        assert [part[id(b)] for b in members[1:]] == [want[id(b)] for b in alone[1:]]
    assert ("curve" in vars(members[0])) == long  # made only where a curve was needed


def test_drawn_bboxes_are_each_drawn_bbox_and_refuse_what_it_refuses():
    from cli.write.pathdata import drawn_bboxes

    rng = np.random.default_rng(2)
    low = rng.normal(size=(50, 2)) * 1e3
    boxes = np.column_stack([low, low + rng.uniform(0, 5, size=(50, 2))])
    boxes[3] = [0.0, 0.0, 0.0, 0.0]  # a point: -0.0 as drawn_bbox gives it
    for y_down in (False, True):
        got = drawn_bboxes(boxes, y_down)
        want = [drawn_bbox(b, y_down) for b in boxes]
        assert [tuple(map(repr, g)) for g in got] == [tuple(map(repr, w)) for w in want]
    for bad in ([[0, 0, 1, np.nan]], [[2, 0, 1, 1]], [[0, 0, 1]]):
        with pytest.raises(ValueError):
            drawn_bboxes(bad)
