"""The agreement rule between the Pinocchio path and the Kane path.

A bare global norm would let an error on a wrist entry (torques of 1e-3 N m)
hide behind the vehicle's (forces of 1e3 N), so every entry is compared with a
scale of its own:

* a generalized force Q (each environment term, their total, h):
  ``|Q_pin,r - Q_kane,r| <= rtol * (|Q_kane,r| + S_r)`` with ``S_r`` Kane's sum for
  entry r evaluated with the norms of all its factors — the sum of the sizes of
  the elementary contributions ``|V_r| |R|``, ``|Omega_r| |T|``
  (:class:`uvms_pin.kane.generalized.GeneralizedForce`), the size of its round-off.
  Only the bodies that speed r moves contribute to ``S_r``, so a wrist entry is
  measured against wrist-sized forces, never against the vehicle's;
* the mass matrix, entry by entry, the same with ``S_rs`` the sizes of the
  contributions to ``M_rs`` (:class:`uvms_pin.kane.generalized.MassMatrix`);
* the accelerations ``a = M^-1 (tau - h)``: the scales of the inputs propagated
  through ``|M^-1|``, ``A = |M^-1| (|tau| + |h| + S_h + (|M| + S_M) |a|)``, and
  ``|a_pin,r - a_kane,r| <= rtol * (|a_kane,r| + A_r)`` (first-order perturbation of
  ``M a = b``: ``da = M^-1 (db - dM a)``, so ``|da| <= |M^-1| (|db| + |dM| |a|)``).

:func:`relative_difference` returns the worst ``|x_pin - x_kane| / (|x_kane| + S)``,
the number compared with ``rtol`` (1e-9 by default).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = [
    "DEFAULT_RTOL",
    "acceleration_scale",
    "relative_differences",
    "relative_difference",
]

FloatArray = NDArray[np.float64]

DEFAULT_RTOL = 1e-9
"""Agreement asked of the two paths (relative, with the scales of this module)."""


def acceleration_scale(
    M: ArrayLike,
    M_scale: ArrayLike,
    a: ArrayLike,
    tau: ArrayLike,
    h: ArrayLike,
    h_scale: ArrayLike,
) -> FloatArray:
    """Scale of each acceleration, the input scales propagated through ``|M^-1|``.

    Args:
        M: Mass matrix (nv, nv).
        M_scale: Round-off scale of M (nv, nv).
        a: Accelerations (nv,).
        tau: Generalized force (nv,).
        h: Nonlinear effects (nv,).
        h_scale: Round-off scale of h (nv,).

    Returns:
        ``|M^-1| (|tau| + |h| + S_h + (|M| + S_M) |a|)``, shape (nv,).
    """
    M = np.asarray(M, dtype=np.float64)
    rhs = (
        np.abs(np.asarray(tau, dtype=np.float64))
        + np.abs(np.asarray(h, dtype=np.float64))
        + np.asarray(h_scale, dtype=np.float64)
        + (np.abs(M) + np.asarray(M_scale, dtype=np.float64))
        @ np.abs(np.asarray(a, dtype=np.float64))
    )
    return np.abs(np.linalg.inv(M)) @ rhs


def relative_differences(x_pin: ArrayLike, x_kane: ArrayLike, scale: ArrayLike) -> FloatArray:
    """Entrywise ``|x_pin - x_kane| / (|x_kane| + scale)``.

    An entry whose difference is exactly zero gives 0 (also when its scale is
    zero); a non-zero difference against a zero scale gives inf.

    Args:
        x_pin: Pinocchio result.
        x_kane: Kane result, same shape.
        scale: Non-negative scale of each entry, same shape.

    Returns:
        The relative differences, same shape.
    """
    x_pin = np.asarray(x_pin, dtype=np.float64)
    x_kane = np.asarray(x_kane, dtype=np.float64)
    diff = np.abs(x_pin - x_kane)
    size = np.abs(x_kane) + np.asarray(scale, dtype=np.float64)
    out = np.zeros(np.broadcast(diff, size).shape)
    nonzero = diff > 0.0
    with np.errstate(divide="ignore"):
        out[nonzero] = np.broadcast_to(diff, out.shape)[nonzero] / np.broadcast_to(
            size, out.shape
        )[nonzero]
    out[~np.isfinite(np.broadcast_to(diff, out.shape))] = np.inf
    return out


def relative_difference(x_pin: ArrayLike, x_kane: ArrayLike, scale: ArrayLike) -> float:
    """The worst entry of :func:`relative_differences` (0 for empty arrays)."""
    rel = relative_differences(x_pin, x_kane, scale)
    return float(rel.max()) if rel.size else 0.0
