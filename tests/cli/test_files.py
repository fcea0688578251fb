"""cli/files.py's gathering of a writer's pieces into large writes."""

from __future__ import annotations

import numpy as np

from cli.files import WRITE, coalesced


def test_the_pieces_come_out_as_the_same_bytes_in_few_writes() -> None:
    rng = np.random.default_rng(3)
    sizes = rng.integers(0, 9000, 2000).tolist() + [0, 3 * WRITE, 5, WRITE, WRITE - 1, 0]
    pieces = [rng.integers(0, 256, n, dtype=np.uint8).tobytes() for n in sizes]
    writes = list(coalesced(iter(pieces)))
    assert b"".join(writes) == b"".join(pieces)
    assert all(writes)  # no empty write
    # every write but the last and those just before a large piece holds WRITE bytes or more
    large = {k for k, w in enumerate(writes) if len(w) >= WRITE}
    small = [k for k, w in enumerate(writes) if len(w) < WRITE]
    assert all(k == len(writes) - 1 or k + 1 in large for k in small)
    # a large piece goes out as the object it is, not copied
    assert any(w is pieces[-5] for w in writes)
    assert len(writes) <= sum(sizes) // WRITE + 4


def test_a_buffer_the_writer_reuses_is_copied_as_it_comes() -> None:
    def writer() -> object:
        buffer = bytearray(b"x" * 100)
        for k in range(30_000):
            buffer[:] = bytes([65 + k % 26]) * 100
            yield buffer

    got = b"".join(coalesced(writer()))  # type: ignore[arg-type]
    assert got == b"".join(bytes([65 + k % 26]) * 100 for k in range(30_000))


def test_nothing_in_nothing_out() -> None:
    assert list(coalesced([])) == []
    assert list(coalesced([b"", b""])) == []
