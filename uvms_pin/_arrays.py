"""Validation of state arrays passed to the public API (private)."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from uvms_pin.errors import StateError

__all__ = ["as_vector", "as_configuration", "QUATERNION_TOLERANCE"]

QUATERNION_TOLERANCE = 1e-6
"""Largest accepted | |quat| - 1 |; smaller deviations are normalized away."""


def as_vector(name: str, value: ArrayLike, size: int) -> NDArray[np.float64]:
    """``value`` as a finite float vector of ``size`` entries (a new array).

    Raises:
        StateError: naming ``name`` for a wrong shape, a non-number or NaN/inf.
    """
    try:
        arr = np.array(value, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise StateError(f"{name} must be an array of {size} numbers: {exc}") from None
    if arr.shape != (size,):
        if arr.size == size and arr.ndim == 2 and 1 in arr.shape:
            arr = arr.reshape(size)
        else:
            raise StateError(f"{name} must have shape ({size},), got {arr.shape}")
    if not np.all(np.isfinite(arr)):
        bad = np.flatnonzero(~np.isfinite(arr)).tolist()
        raise StateError(f"{name} has non-finite entries at indices {bad}: {arr[bad].tolist()}")
    return arr


def as_configuration(value: ArrayLike, nq: int) -> NDArray[np.float64]:
    """A configuration q = [p_W (3), quaternion x y z w (4), joints], checked.

    A quaternion within :data:`QUATERNION_TOLERANCE` of unit norm is normalized;
    one further off is refused.

    Raises:
        StateError: for a wrong shape, non-finite entries or a non-unit quaternion.
    """
    q = as_vector("q", value, nq)
    norm = float(np.linalg.norm(q[3:7]))
    if abs(norm - 1.0) > QUATERNION_TOLERANCE:
        raise StateError(
            f"q[3:7] (vehicle quaternion x, y, z, w) must have unit norm, got norm {norm:.9g} "
            f"(tolerance {QUATERNION_TOLERANCE:g})"
        )
    q[3:7] /= norm
    return q
