"""Validation of state arrays passed to the public API (private).

The common case — a C-contiguous, aligned float64 vector of the right size,
finite, with a unit quaternion — is checked in a few hundred nanoseconds and
passed through without a copy (the API never writes into its inputs); anything
else takes the slow path, which converts into a new C-contiguous float64 array
(strided and reversed views, other dtypes, lists and tuples), reports precisely
what is wrong, or normalizes a quaternion that is close to unit norm (returning
a copy). Every array this module returns may be handed to compiled code (its
pointer is read as ``size`` consecutive doubles).

Only exact conversions are accepted: booleans, integers and floats whose value
float64 holds exactly. Complex numbers, strings, other objects and integers or
long doubles that float64 would round raise :class:`~uvms_pin.errors.StateError`.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from uvms_pin.errors import StateError

__all__ = [
    "as_vector",
    "as_configuration",
    "as_float_array",
    "is_compiled_ready",
    "QUATERNION_TOLERANCE",
    "UNIT_EXACT",
]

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


def is_compiled_ready(value: object, shape: tuple[int, ...]) -> bool:
    """True for an ndarray compiled code may read as is: float64, C-contiguous, aligned.

    The fast-path test of the API (a few hundred nanoseconds): exactly an
    ``np.ndarray`` (no subclass), dtype float64, the given shape, and the flag
    ``carray`` (C-contiguous, aligned and writeable), so that its data pointer
    addresses ``prod(shape)`` consecutive doubles (the compiled core reads a
    read-only array too; the flag keeps the API's own arrays writeable, as the
    checks return them). It does not check the values.
    """
    if type(value) is not _ndarray:
        return False
    arr: NDArray[np.float64] = value  # type: ignore[assignment]
    if arr.dtype != _float64 or arr.shape != shape:
        return False
    return bool(arr.flags.carray)


_EXACT_KINDS = "biuf"  # bool, signed and unsigned integers, floats


def _exact_element(x: object) -> float:
    """One element of an object array as a float, or ValueError when not exact."""
    if isinstance(x, (bool, np.bool_, int, np.integer, float, np.floating)):
        try:
            f = float(x)  # type: ignore[arg-type]
        except OverflowError:
            bits = int(x).bit_length()  # type: ignore[call-overload]
            raise ValueError(f"an integer of {bits} bits is beyond float64's range"
                             ) from None
        if math.isfinite(f) and isinstance(x, (int, np.integer)) and int(f) != int(x):
            raise ValueError(f"the integer {x} has no exact float64 value")
        if isinstance(x, np.floating) and math.isfinite(f) and x != f:
            raise ValueError(f"the {type(x).__name__} {x!r} has no exact float64 value")
        return f
    raise ValueError(f"{type(x).__name__} {x!r} is not a real number")


def as_float_array(name: str, value: ArrayLike, what: str = "an array of real numbers"
                   ) -> NDArray[np.float64]:
    """``value`` as a new-or-same C-contiguous, aligned, writeable float64 array (any shape).

    Conversions must be exact: complex, strings and other objects, and integers
    or long doubles that float64 would round, are refused. Values are not
    checked for finiteness here.

    Args:
        name: The argument's name, for messages.
        value: Any array-like.
        what: What the argument must be, for messages ("an array of 11 numbers").

    Raises:
        StateError: naming ``name`` for anything that is not exactly real numbers.
    """
    if type(value) is _ndarray:
        src: np.ndarray = value  # type: ignore[assignment]
    elif value is None:
        raise StateError(f"{name} must be {what}, got None")
    elif isinstance(value, np.ma.MaskedArray) and np.ma.is_masked(value):
        raise StateError(f"{name} is a masked array with masked entries; numpy would drop "
                         "the mask: pass the values to use (e.g. value.filled(...))")
    else:
        try:
            src = np.asarray(value)
        except (TypeError, ValueError) as exc:
            raise StateError(f"{name} must be {what}: {exc}") from None
    kind = src.dtype.kind
    if kind == "O":
        try:
            out = np.array([_exact_element(x) for x in src.reshape(-1)],
                           dtype=np.float64).reshape(src.shape)
        except ValueError as exc:
            raise StateError(f"{name} must be {what}: {exc}") from None
        return out
    if kind not in _EXACT_KINDS:
        raise StateError(f"{name} must be {what}, got dtype {src.dtype} "
                         f"(converting it to float64 would not be exact)")
    out = np.ascontiguousarray(src, dtype=np.float64)
    if not out.flags.carray:  # read-only (or unaligned): an owned, writeable copy
        out = out.copy()
    if src.dtype != _float64 and src.dtype.itemsize >= 8 and kind != "b":
        with np.errstate(invalid="ignore", over="ignore"):
            finite = np.isfinite(out)
            back = out.astype(src.dtype)
        inexact = finite & (back != src)
        if np.any(inexact):
            k = int(np.flatnonzero(inexact.reshape(-1))[0])
            raise StateError(f"{name} has entries float64 cannot hold exactly: "
                             f"{name}.flat[{k}] = {src.reshape(-1)[k]!r} ({src.dtype})")
    return out


def _slow_vector(name: str, value: ArrayLike, size: int) -> NDArray[np.float64]:
    arr = as_float_array(name, value, f"an array of {size} numbers")
    if arr.shape != (size,):
        hint = (f" (a {'row' if arr.shape[0] == 1 else 'column'}: pass a 1-D array, e.g. "
                f"np.ravel({name}))" if arr.size == size and arr.ndim == 2 else "")
        raise StateError(f"{name} must have shape ({size},), got {arr.shape}{hint}")
    if not np.all(np.isfinite(arr)):
        bad = np.flatnonzero(~np.isfinite(arr)).tolist()
        raise StateError(f"{name} has non-finite entries at indices {bad}: {arr[bad].tolist()}")
    return arr


def as_vector(name: str, value: ArrayLike, size: int) -> NDArray[np.float64]:
    """``value`` as a finite, C-contiguous float64 vector of ``size`` entries.

    The result may be the caller's array (when it already is one) and must not be
    written to; it may be handed to compiled code.

    Raises:
        StateError: naming ``name`` for a wrong shape, a non-number, an inexact
            conversion or NaN/inf.
    """
    if is_compiled_ready(value, (size,)) and _is_finite_vector(value):  # type: ignore[arg-type]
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
