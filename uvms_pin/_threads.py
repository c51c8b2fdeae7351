"""Worker-thread counts of the batch methods and rollouts, checked once per call.

``threads=None`` means every core the process may use (:func:`max_threads`: the
``UVMS_PIN_THREADS`` environment variable if set, else the cores in the
process's affinity mask); an integer from 1 to that count runs the call on that
many C++ threads of the compiled core (``uvms_pin/native/src/core.hpp``,
``parallel_rows``), each with its own workspace.
"""

from __future__ import annotations

import operator
import os

from uvms_pin.errors import StateError, UVMSError

__all__ = ["max_threads", "check_threads"]


def max_threads() -> int:
    """Most worker threads a call may use: ``UVMS_PIN_THREADS`` if set, else the cores.

    The default of the compiled batches and rollouts for ``threads=None``.
    """
    value = os.environ.get("UVMS_PIN_THREADS", "")
    if value.strip():
        try:
            n = int(value)
        except ValueError:
            raise UVMSError(f"UVMS_PIN_THREADS must be a positive integer, got {value!r}"
                            ) from None
        if n < 1:
            raise UVMSError(f"UVMS_PIN_THREADS must be a positive integer, got {value!r}")
        return n
    return max(1, len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity")
               else (os.cpu_count() or 1))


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
                         f"this process may use, UVMS_PIN_THREADS), got {n}")
    return int(n)
