"""Worker-thread counts of the batch methods and rollouts: checked once, applied per call.

``threads=None`` means every core the process may use (numba's thread count,
``NUMBA_NUM_THREADS``, by default the number of cores); an integer from 1 to that
count runs the call on that many threads. Today the batch methods run on numba's
threads (:func:`batch_threads` masks them for the calling Python thread only:
``numba.set_num_threads`` is thread-local) and :func:`uvms_pin.sim.rollout.rollout`
on a pool of Python threads (the compiled steps release the GIL).
"""

from __future__ import annotations

import operator
from collections.abc import Iterator
from contextlib import contextmanager

import numba

from uvms_pin.errors import StateError

__all__ = ["max_threads", "check_threads", "batch_threads"]


def max_threads() -> int:
    """Most worker threads a call may use: numba's thread count (``NUMBA_NUM_THREADS``)."""
    return int(numba.config.NUMBA_NUM_THREADS)


def check_threads(threads: object) -> int | None:
    """``threads`` as an int from 1 to :func:`max_threads`, or None; StateError otherwise."""
    if threads is None:
        return None
    limit = max_threads()
    try:
        if isinstance(threads, bool):
            raise TypeError
        n = operator.index(threads)  # type: ignore[call-overload]
    except TypeError:
        raise StateError(f"threads must be None or an integer from 1 to {limit}, "
                         f"got {threads!r}") from None
    if not 1 <= n <= limit:
        raise StateError(f"threads must be None or an integer from 1 to {limit} (the cores "
                         f"this process may use, NUMBA_NUM_THREADS), got {n}")
    return int(n)


@contextmanager
def batch_threads(threads: int | None) -> Iterator[None]:
    """Run the numba batch kernels of the calling thread on ``threads`` threads (None: all).

    ``threads`` must have been checked by :func:`check_threads`. The previous count of
    the calling thread is restored on exit.
    """
    if threads is None:
        yield
        return
    before = numba.get_num_threads()
    numba.set_num_threads(threads)
    try:
        yield
    finally:
        numba.set_num_threads(before)
