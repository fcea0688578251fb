"""Work in a few threads: numpy (and shapely) release the GIL inside their loops.

The kernels (the build, uniform sampling) cut their work into blocks that
stay in cache and write disjoint slices of preallocated outputs, so the
blocks may run in any order and at the same time: the result is the same
bits as a serial run.  The report runs its independent parts (crossings,
length, inflections) side by side the same way.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from typing import Any

#: Threads for the blocks (at most 4: memory bandwidth, not cores, limits these
#: kernels); 1 runs every block in the calling thread.
THREADS = min(4, os.cpu_count() or 1)


def each_block(task: Callable[[int], None], starts: range) -> None:
    """``task(lo)`` for every block start; in :data:`THREADS` threads when there are many.

    The blocks write disjoint slices of the outputs, so the result does not
    depend on the order they run in.
    """
    if THREADS < 2 or len(starts) < 4:
        for lo in starts:
            task(lo)
        return
    from concurrent.futures import ThreadPoolExecutor

    with ThreadPoolExecutor(THREADS) as pool:
        for _ in pool.map(task, starts):
            pass


def concurrently(tasks: list[Callable[[], Any]], *, worth: bool = True) -> list[Any]:
    """The results of independent ``tasks``, run in :data:`THREADS` threads if ``worth``.

    For parts of an analysis that share only read-only inputs; the longest
    task should come first.  Small inputs pass ``worth=False``: a pool costs
    about a millisecond.
    """
    if THREADS < 2 or not worth or len(tasks) < 2:
        return [task() for task in tasks]
    from concurrent.futures import ThreadPoolExecutor

    with ThreadPoolExecutor(min(THREADS, len(tasks))) as pool:
        futures = [pool.submit(task) for task in tasks]
        return [f.result() for f in futures]
