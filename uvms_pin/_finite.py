"""The message for a result that is not finite: which input is out of range (private).

Finite inputs can still give non-finite dynamics: drag grows as ``|v|^2``, the
world-frame Jacobian as the vehicle's distance from the origin, so a speed of
1e200 or a position of 1e300 overflows float64. The compiled code flags such a
result (status ``NOT_FINITE``) and the API raises
:class:`~uvms_pin.errors.StateError` with :func:`too_large_message`, which names
the largest-magnitude input entry (the quaternion q[3:7], of unit norm, is left out).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import ArrayLike

from uvms_pin.errors import StateError

__all__ = ["too_large_message", "largest_entry", "check_finite"]


def largest_entry(**inputs: ArrayLike) -> tuple[str, str, float]:
    """``(name, index, value)`` of the input entry of largest magnitude.

    Args:
        **inputs: Arrays by argument name; a configuration must be named ``q`` or
            ``Q`` (its quaternion columns 3:7 are skipped).

    Returns:
        The argument name, the index as text (``"0"`` or ``"2, 0"``) and the value.
    """
    best = ("", "", 0.0)
    for name, value in inputs.items():
        arr = np.array(value, dtype=np.float64)
        if arr.size == 0:
            continue
        if name in ("q", "Q"):
            arr[..., 3:7] = 0.0
        magnitude = np.abs(arr)
        flat = int(np.argmax(magnitude))
        if magnitude.flat[flat] > abs(best[2]) or not best[0]:
            index = ", ".join(str(int(i)) for i in np.unravel_index(flat, arr.shape))
            best = (name, index, float(arr.flat[flat]))
    return best


def too_large_message(**inputs: ArrayLike) -> str:
    """``"v has entries too large for finite dynamics: |v[0]| = 1e+200"`` for these inputs."""
    name, index, value = largest_entry(**inputs)
    return (f"{name} has entries too large for finite dynamics: |{name}[{index}]| = "
            f"{abs(value):.3g} (the result overflows float64; the largest input entry is "
            f"named)")


def check_finite(results: Sequence[ArrayLike], **inputs: ArrayLike) -> None:
    """Raise StateError naming the largest input when a result is not finite.

    Args:
        results: The computed arrays.
        **inputs: The inputs they were computed from, by argument name (as
            :func:`too_large_message`).
    """
    for out in results:
        arr = np.asarray(out)
        with np.errstate(over="ignore", invalid="ignore"):
            total = float(arr.sum())  # finite sum: every entry is finite
        if total - total != 0.0 and not np.all(np.isfinite(arr)):
            raise StateError(too_large_message(**inputs))
