"""Small validators shared by the parameter dataclasses (private)."""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hydrodynamics.errors import HydrodynamicsError


def _shown(value: object) -> str:
    """``repr`` of a value for an error message; a numpy scalar as its Python number."""
    return repr(value.item() if isinstance(value, np.generic) else value)


def positive(name: str, value: float, where: str = "") -> float:
    """Return ``value`` as float if finite and > 0, else raise naming it."""
    try:
        x = float(value)
    except (TypeError, ValueError) as exc:
        raise HydrodynamicsError(f"{where}{name} must be a number, got {value!r}") from exc
    if not math.isfinite(x) or x <= 0.0:
        raise HydrodynamicsError(f"{where}{name} must be finite and > 0, got {_shown(value)}")
    return x


def bounded_positive(name: str, value: float, lower: float, upper: float,
                     where: str = "", unit: str = "") -> float:
    """Return ``value`` as float if finite and in ``[lower, upper]``, else raise naming it.

    The bounds keep every derived quantity (volumes, added masses, drag areas)
    finite and away from underflow; the callers document theirs.
    """
    x = positive(name, value, where)
    if not lower <= x <= upper:
        raise HydrodynamicsError(
            f"{where}{name} must lie in [{lower:g}, {upper:g}]{' ' + unit if unit else ''}, "
            f"got {_shown(value)}"
        )
    return x


def non_negative(name: str, value: float, where: str = "") -> float:
    """Return ``value`` as float if finite and >= 0, else raise naming it."""
    try:
        x = float(value)
    except (TypeError, ValueError) as exc:
        raise HydrodynamicsError(f"{where}{name} must be a number, got {value!r}") from exc
    if not math.isfinite(x) or x < 0.0:
        raise HydrodynamicsError(f"{where}{name} must be finite and >= 0, got {_shown(value)}")
    return x


def finite_vector(
    name: str, value: ArrayLike | Sequence[float], size: int, where: str = ""
) -> NDArray[np.float64]:
    """Return ``value`` as a read-only float array of ``size`` finite entries."""
    try:
        arr = np.array(value, dtype=np.float64).reshape(-1)
    except (TypeError, ValueError) as exc:
        raise HydrodynamicsError(f"{where}{name} must be {size} numbers, got {value!r}") from exc
    if arr.size != size:
        raise HydrodynamicsError(f"{where}{name} must have {size} entries, got {arr.size}")
    if not np.all(np.isfinite(arr)):
        raise HydrodynamicsError(f"{where}{name} must be finite, got {arr.tolist()}")
    arr.setflags(write=False)
    return arr


def rotation_matrix(name: str, value: ArrayLike, where: str = "") -> NDArray[np.float64]:
    """Return ``value`` as a read-only proper rotation matrix (3, 3)."""
    arr = np.array(value, dtype=np.float64)
    if arr.shape != (3, 3) or not np.all(np.isfinite(arr)):
        raise HydrodynamicsError(f"{where}{name} must be a finite 3x3 matrix")
    if not np.allclose(arr.T @ arr, np.eye(3), atol=1e-9) or np.linalg.det(arr) < 0.0:
        raise HydrodynamicsError(f"{where}{name} is not a proper rotation matrix")
    arr.setflags(write=False)
    return arr


def symmetric_psd(name: str, value: ArrayLike, where: str = "") -> NDArray[np.float64]:
    """Return ``value`` as a read-only symmetric positive semi-definite (6, 6) matrix.

    Symmetry and definiteness are checked to a tolerance of 1e-9 times the largest
    entry, so round-off from a transform does not trip the check.
    """
    arr = np.array(value, dtype=np.float64)
    if arr.shape != (6, 6):
        raise HydrodynamicsError(f"{where}{name} must be a 6x6 matrix, got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise HydrodynamicsError(f"{where}{name} must be finite")
    scale = max(float(np.max(np.abs(arr))), 1e-300)
    asym = float(np.max(np.abs(arr - arr.T)))
    if asym > 1e-9 * scale:
        raise HydrodynamicsError(
            f"{where}{name} must be symmetric; largest |M - M^T| entry is {asym:.3g}"
        )
    sym = 0.5 * (arr + arr.T)
    lam_min = float(np.linalg.eigvalsh(sym)[0])
    if lam_min < -1e-9 * scale:
        raise HydrodynamicsError(
            f"{where}{name} must be positive semi-definite; smallest eigenvalue is {lam_min:.6g}"
        )
    sym.setflags(write=False)
    return sym


def damping_matrix(
    name: str, value: ArrayLike, *, dissipative: bool, where: str = ""
) -> NDArray[np.float64]:
    """Return a read-only (6, 6) damping matrix from 6 (diagonal) or 36 (row-major) numbers.

    With ``dissipative``, the symmetric part must be positive semi-definite (to
    1e-9 times the largest entry), so that ``nu^T D nu >= 0`` for every nu.
    """
    try:
        arr = np.array(value, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise HydrodynamicsError(f"{where}{name} must be 6 or 36 numbers, got {value!r}") from exc
    if arr.size == 6 and arr.shape in {(6,), (1, 6), (6, 1)}:
        arr = np.diag(arr.reshape(-1))
    elif arr.size == 36 and arr.shape in {(36,), (6, 6)}:
        arr = arr.reshape(6, 6)
    else:
        raise HydrodynamicsError(
            f"{where}{name} must be 6 (diagonal) or 36 (row-major 6x6) numbers, "
            f"got shape {arr.shape}"
        )
    if not np.all(np.isfinite(arr)):
        raise HydrodynamicsError(f"{where}{name} must be finite, got {arr.tolist()}")
    if dissipative:
        scale = max(float(np.max(np.abs(arr))), 1e-300)
        lam_min = float(np.linalg.eigvalsh(0.5 * (arr + arr.T))[0])
        if lam_min < -1e-9 * scale:
            raise HydrodynamicsError(
                f"{where}{name} must be dissipative (positive = dissipative): the "
                f"smallest eigenvalue of its symmetric part is {lam_min:.6g}"
            )
    arr = np.ascontiguousarray(arr)
    arr.setflags(write=False)
    return arr


def quadratic_damping_matrix(name: str, value: ArrayLike, where: str = "") -> NDArray[np.float64]:
    """Return a read-only (6, 6) quadratic damping Q whose law never adds energy.

    Checks a diagonal >= 0 and, for every k, ``Q[k, k] >= (1/3) sum_{j != k}
    |Q[k, j]| + (2/3) sum_{i != k} |Q[i, k]|``: by Young's inequality
    (``a b^2 <= a^3/3 + 2 b^3/3``) this makes ``sum_ij nu_i Q_ij |nu_j| nu_j >= 0``.
    """
    arr = np.array(damping_matrix(name, value, dissipative=False, where=where))
    diag = np.diag(arr)
    if np.any(diag < 0.0):
        k = int(np.argmin(diag))
        raise HydrodynamicsError(
            f"{where}{name} diagonal must be >= 0 (positive = dissipative), "
            f"got {float(diag[k])!r} at ({k}, {k})"
        )
    off = np.abs(arr - np.diag(diag))
    bound = off.sum(axis=1) / 3.0 + 2.0 * off.sum(axis=0) / 3.0
    scale = max(float(np.max(np.abs(arr))), 1e-300)
    short = bound - diag
    if np.any(short > 1e-9 * scale):
        k = int(np.argmax(short))
        raise HydrodynamicsError(
            f"{where}{name} off-diagonal entries too large to be surely dissipative: "
            f"Q[{k}, {k}] = {diag[k]:.6g} < (1/3) row + (2/3) column off-diagonal "
            f"sum = {bound[k]:.6g}"
        )
    arr.setflags(write=False)
    return arr
