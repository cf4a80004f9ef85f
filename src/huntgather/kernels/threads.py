"""How many threads a batch runs on, and the pool of worker threads that runs it."""

from __future__ import annotations

import itertools
import os
from concurrent.futures import ThreadPoolExecutor

import numba


def numba_threads() -> int:
    """The thread count numba was given, NUMBA_NUM_THREADS (by default the number of CPUs)."""
    # numba.config sets its options from the environment when imported; its stubs list none.
    return int(numba.config.NUMBA_NUM_THREADS)  # type: ignore[attr-defined]


_threads = numba_threads()
_pool: ThreadPoolExecutor | None = None
_pool_key = (0, 0)


def set_threads(n: int | None = None) -> int:
    """Run batches on n threads; returns the number now in use.

    None: as many as numba's NUMBA_NUM_THREADS, by default the number of CPUs.
    """
    global _threads
    _threads = max(1, numba_threads() if n is None else int(n))
    return _threads


def threads() -> int:
    """How many threads batches run on."""
    return _threads


def chunks(n: int) -> list[tuple[int, int]]:
    """Split robots 0 .. n - 1 into contiguous ranges for the threads.

    A few per thread, so that robots whose episodes end early do not leave a thread idle.
    """
    parts = max(1, 1 if _threads == 1 else min(n, 4 * _threads))
    edges = [round(i * n / parts) for i in range(parts + 1)]
    return [(a, b) for a, b in itertools.pairwise(edges) if b > a] or [(0, 0)]


def pool() -> ThreadPoolExecutor:
    """The worker threads, made on first use.

    Made again when the thread count changes or in a forked child process (which inherits the pool
    but not its threads).
    """
    global _pool, _pool_key
    key = (_threads, os.getpid())
    if _pool is None or _pool_key != key:
        if _pool is not None and _pool_key[1] == key[1]:
            _pool.shutdown(wait=False)
        _pool, _pool_key = ThreadPoolExecutor(_threads, thread_name_prefix="huntgather"), key
    return _pool
