"""Motion relative to a constant, irrotational current (paper section 40.3.1)."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hydrodynamics.spatial import cross

__all__ = ["relative_twist", "relative_twist_rate_offset"]

FloatArray = NDArray[np.float64]


def relative_twist(nu_L: ArrayLike, R_WL: ArrayLike, v_c_W: ArrayLike) -> FloatArray:
    """Twist of a body relative to the water, ``nu_r = nu - [R_WL^T v_c_W; 0]``.

    Args:
        nu_L: Body twist [v; w] at the link origin [m/s, rad/s], shape (..., 6), link frame.
        R_WL: Orientation of the link in W, shape (..., 3, 3).
        v_c_W: Current velocity [m/s], shape (3,), world frame.

    Returns:
        Relative twist [m/s, rad/s], shape (..., 6), link frame.
    """
    nu = np.array(nu_L, dtype=np.float64)
    v_c_L = np.einsum("...ji,j->...i", np.asarray(R_WL, dtype=np.float64), np.asarray(v_c_W))
    nu[..., :3] -= v_c_L
    return nu


def relative_twist_rate_offset(nu_L: ArrayLike, R_WL: ArrayLike, v_c_W: ArrayLike) -> FloatArray:
    """``d/dt nu_r - d/dt nu`` in the body frame: ``[w x (R_WL^T v_c_W); 0]``.

    The current is constant in W, so its body-frame components change as the body
    turns: ``d/dt (R^T v_c) = -w x (R^T v_c)``, hence ``+w x (R^T v_c)`` in the
    rate of the relative twist (docs/hydrodynamics.md).

    Args:
        nu_L: Body twist [v; w] [m/s, rad/s], shape (..., 6), link frame.
        R_WL: Orientation of the link in W, shape (..., 3, 3).
        v_c_W: Current velocity [m/s], shape (3,), world frame.

    Returns:
        Offset [m/s^2, rad/s^2], shape (..., 6), link frame.
    """
    nu = np.asarray(nu_L, dtype=np.float64)
    v_c_L = np.einsum("...ji,j->...i", np.asarray(R_WL, dtype=np.float64), np.asarray(v_c_W))
    out = np.zeros(nu.shape)
    out[..., :3] = cross(nu[..., 3:], v_c_L)
    return out
