"""Validation of state arrays passed to the public API (private).

The common case — a float64 vector of the right size, finite, with a unit
quaternion — is checked in a few hundred nanoseconds and passed through without
a copy (the API never writes into its inputs); anything else takes the slow path,
which converts, reports precisely what is wrong, or normalizes a quaternion that
is close to unit norm (returning a copy).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from uvms_pin.errors import StateError

__all__ = ["as_vector", "as_configuration", "QUATERNION_TOLERANCE", "UNIT_EXACT"]

QUATERNION_TOLERANCE = 1e-6
"""Largest accepted | |quat| - 1 |; smaller deviations are normalized away."""

UNIT_EXACT = 1e-12  # below this deviation the quaternion is used as given
_ndarray = np.ndarray
_float64 = np.dtype(np.float64)


def _is_finite_vector(arr: NDArray[np.float64]) -> bool:
    total = float(arr.sum())
    if total - total == 0.0:  # the sum is finite, so is every entry
        return True
    return bool(np.all(np.isfinite(arr)))  # overflowing sum of finite entries


def _slow_vector(name: str, value: ArrayLike, size: int) -> NDArray[np.float64]:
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


def as_vector(name: str, value: ArrayLike, size: int) -> NDArray[np.float64]:
    """``value`` as a finite float vector of ``size`` entries (not to be written to).

    Raises:
        StateError: naming ``name`` for a wrong shape, a non-number or NaN/inf.
    """
    if (
        type(value) is _ndarray
        and value.dtype == _float64  # type: ignore[union-attr]
        and value.shape == (size,)  # type: ignore[union-attr]
        and _is_finite_vector(value)  # type: ignore[arg-type]
    ):
        return value  # type: ignore[return-value]
    return _slow_vector(name, value, size)


def as_configuration(value: ArrayLike, nq: int) -> NDArray[np.float64]:
    """A configuration q = [p_W (3), quaternion x y z w (4), joints], checked.

    A quaternion within :data:`QUATERNION_TOLERANCE` of unit norm is normalized
    (in a copy); one further off is refused.

    Raises:
        StateError: for a wrong shape, non-finite entries or a non-unit quaternion.
    """
    q = as_vector("q", value, nq)
    x, y, z, w = q[3], q[4], q[5], q[6]
    norm2 = x * x + y * y + z * z + w * w
    if abs(norm2 - 1.0) <= UNIT_EXACT:
        return q
    norm = math.sqrt(norm2)
    if abs(norm - 1.0) > QUATERNION_TOLERANCE:
        raise StateError(
            f"q[3:7] (vehicle quaternion x, y, z, w) must have unit norm, got norm {norm:.9g} "
            f"(tolerance {QUATERNION_TOLERANCE:g})"
        )
    q = q.copy()
    q[3:7] /= norm
    return q
