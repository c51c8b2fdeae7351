"""Worker-thread counts of the batch methods and rollouts, checked once per call.

``threads=None`` means every core the process may use (:func:`max_threads`: the
``UVMS_PIN_THREADS`` environment variable if set, else the cores in the
process's affinity mask); an integer from 1 to that count runs the call on that
many C++ threads of the compiled core (``uvms_pin/native/src/core.hpp``,
``parallel_rows``), each with its own workspace.
"""

from __future__ import annotations

import operator

from uvms_pin.dynamics.fast import default_threads
from uvms_pin.errors import StateError

__all__ = ["max_threads", "check_threads"]


def max_threads() -> int:
    """Most worker threads a call may use (``UVMS_PIN_THREADS``, else the cores)."""
    return default_threads()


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
