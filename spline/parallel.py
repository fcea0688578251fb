"""Work in a few threads: numpy (and shapely) release the GIL inside their loops.

The kernels (the build, uniform sampling) cut their work into blocks that
stay in cache and write disjoint slices of preallocated outputs, so the
blocks may run in any order and at the same time: the result is the same
bits as a serial run.  The report runs its independent parts (crossings,
length, inflections) side by side the same way, and the crossing search
halves one batch of pairs while the next is found (:func:`pipelined`).
"""

from __future__ import annotations

import os
from collections import deque
from collections.abc import Callable, Iterable, Iterator
from typing import Any, TypeVar

T = TypeVar("T")
R = TypeVar("R")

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


def pipelined(items: Iterable[T], work: Callable[[T], R], *, worth: bool = True) -> Iterator[R]:
    """``work(item)`` of every item, in the items' order, with up to :data:`THREADS` of them
    running in threads while the calling thread makes the next items.

    For a producer and a consumer that are both numpy (or shapely) loops: the
    producer's next item is made while the last ones are worked on.  At most
    :data:`THREADS` items are waiting or running at a time, so memory stays
    bounded; an exception in ``work`` is raised here, and the items not yet
    worked on are dropped.  ``worth=False`` (or one thread) works each item in
    the calling thread as it comes.  Memory: up to :data:`THREADS` items and
    their work's temporaries at once, besides the one being made.  The
    crossing search runs it inside :func:`concurrently`'s pool (the report):
    two pools, more threads than cores for a while, which only shares the cores.
    """
    if THREADS < 2 or not worth:
        for item in items:
            yield work(item)
        return
    from concurrent.futures import Future, ThreadPoolExecutor

    pending: deque[Future[R]] = deque()
    with ThreadPoolExecutor(THREADS) as pool:
        try:
            for item in items:
                pending.append(pool.submit(work, item))
                while len(pending) >= THREADS:
                    yield pending.popleft().result()
            while pending:
                yield pending.popleft().result()
        finally:
            for f in pending:
                f.cancel()
